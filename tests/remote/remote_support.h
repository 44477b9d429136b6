// Databases the remote-reading tests serve, made by the real command, and
// comparisons of what a database read by URL and the same file read locally hold.
#pragma once

#include <filesystem>
#include <string>

#include "mocapdb/database.h"

namespace mocapdb::testing {

// generate + import + annotate: `motions` motions of `frames` frames, seed `seed`.
void MakeServedDatabase(const std::filesystem::path& work, const std::filesystem::path& db,
                        int motions, int frames, int seed);

// Fails the test unless `remote` holds exactly the motions of `local`: the
// same keys, skeletons, frame times and the same bits of every rotation and
// translation.
void ExpectSameMotions(const Database& local, const Database& remote);

}  // namespace mocapdb::testing
