// Argument parsing shared by `mocapdb select` and `mocapdb synthesize`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "mocapdb/selector.h"
#include "mocapdb/status.h"
#include "presentation/args.h"

namespace mocapdb::cli {

// Reads --threshold, --window, --pick, --k, --band and --budget (those
// present) into *options; errors name the option. The caller declares the old
// spellings with DeclareSelectRenames.
Status ParseSelectOptions(const Args& args, SelectOptions* options);
// --mode for --pick and --budget-us T for --budget Tus (spec/cli.md, "Renamed").
void DeclareSelectRenames(Args* args);

// "KEY" or "KEY@FRAME" (the last '@' followed by digits only marks the frame).
struct MotionPoint {
  std::string key;
  std::optional<uint32_t> frame;
};
Result<MotionPoint> ParseMotionPoint(const std::string& text);

}  // namespace mocapdb::cli
