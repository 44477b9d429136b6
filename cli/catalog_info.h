// `mocapdb info CATALOG`: the summary of a catalog (spec/catalog.md section 5):
// its entries and their counts, where a database's summary shows one file's
// superblock figures.
#pragma once

#include <string>

namespace mocapdb::cli {

// Prints the summary (text, or one JSON object) and returns the exit status.
int PrintCatalogInfo(const std::string& path, bool as_json);

}  // namespace mocapdb::cli
