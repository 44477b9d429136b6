// --key-from and --key-prefix, shared by `import` and `annotate` so that both
// give a file the same key (spec/keys.md).
#pragma once

#include "mocapdb/motion_keys.h"
#include "mocapdb/status.h"
#include "presentation/args.h"

namespace mocapdb::cli {

inline constexpr char kKeyOptionsHelp[] =
    "  --key-from R    how files get their keys: auto (default: the path relative\n"
    "                  to its directory argument without the extension, such as\n"
    "                  subject01/walk, and the stem for a file named directly),\n"
    "                  stem (always the stem) or path (always the path)\n"
    "  --key-prefix P  put P before every key (add a '/' yourself: 'cmu/')\n";

// The rule the options ask for. REQUIRES: args declares "key-from" and "key-prefix".
Result<KeyRule> ParseKeyRule(const Args& args);

}  // namespace mocapdb::cli
