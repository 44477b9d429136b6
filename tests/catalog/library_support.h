// Libraries for the catalog tests, built with the command: a generated corpus
// (imported with features, annotated) and the shared CMU data (subject 6 with
// its phase annotations, plus the 31-joint Hahne files in another layout, so
// that two skeletons and two layouts meet in one library).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace mocapdb::testing {

// Builds the generated library at dir/whole.mocap; returns its path (empty on failure,
// with the test failed).
std::string BuildGeneratedLibrary(const std::filesystem::path& dir);
// Builds the CMU library at dir/cmu.mocap from `data` (../shared/data).
std::string BuildCmuLibrary(const std::filesystem::path& dir, const std::filesystem::path& data);
// `mocapdb shard DB --into 4 --by BY DIR/NAME`; returns the catalog's path.
std::string ShardInto4(const std::string& db, const std::string& by,
                       const std::filesystem::path& out);

}  // namespace mocapdb::testing
