#include "presentation/key_args.h"

namespace mocapdb::cli {

Result<KeyRule> ParseKeyRule(const Args& args) {
  KeyRule rule;
  if (auto from = args.Value("key-from")) {
    MOCAPDB_ASSIGN_OR_RETURN(rule.from, ParseKeyFrom(*from));
  }
  rule.prefix = args.Value("key-prefix").value_or("");
  return rule;
}

}  // namespace mocapdb::cli
