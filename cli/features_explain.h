// `mocapdb features DB --explain KEY`: how the schema's roles bind to a
// motion's skeleton, rule by rule (spec/features.md section 2.4).
#pragma once

#include <string>

#include "mocapdb/database.h"

namespace mocapdb::cli {

// Prints the binding of KEY (a table, or --json); the exit status: 0 when every
// role is bound, 1 when one is not or on an error.
int ExplainBinding(const Database& db, const std::string& key, bool json);

}  // namespace mocapdb::cli
