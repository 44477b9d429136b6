#include "presentation/select_args.h"

#include <limits>

namespace mocapdb::cli {

Status ParseSelectOptions(const Args& args, SelectOptions* options) {
  if (auto text = args.Value("threshold")) {
    MOCAPDB_ASSIGN_OR_RETURN(double threshold, ParseDouble(*text, "--threshold"));
    if (!(threshold >= 0)) return Status::InvalidArgument("--threshold must be >= 0");
    options->threshold = threshold;
  }
  if (auto text = args.Value("window")) {
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t window, ParseUnsigned(*text, "--window"));
    if (window == 0 || window > 1000) {
      return Status::InvalidArgument("--window must be between 1 and 1000 frames");
    }
    options->window = static_cast<uint32_t>(window);
  }
  if (auto text = args.Value("pick")) {
    MOCAPDB_RETURN_IF_ERROR(ParseSelectMode(*text, options));
  } else {
    options->mode = DefaultSelectMode(options->threshold);
  }
  if (auto text = args.Value("k")) {
    // The K nearest: `best` is K = 1, and `first` stops at one.
    if (args.Value("pick").value_or("best") != "best") {
      return Status::InvalidArgument("--k goes with --pick best (the K nearest) or alone");
    }
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t k, ParseUnsigned(*text, "--k"));
    if (k == 0 || k > std::numeric_limits<uint32_t>::max()) {
      return Status::InvalidArgument("--k must be between 1 and 2^32 - 1");
    }
    options->mode = SelectMode::kKBest;
    options->k = static_cast<uint32_t>(k);
  }
  if (auto text = args.Value("band")) {
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t band, ParseUnsigned(*text, "--band"));
    if (band > std::numeric_limits<uint32_t>::max()) {
      return Status::InvalidArgument("--band is too large");
    }
    options->dtw.band_radius = static_cast<uint32_t>(band);
  }
  if (auto text = args.Value("budget")) {
    MOCAPDB_ASSIGN_OR_RETURN(Microseconds budget, ParseDuration(*text, "--budget"));
    options->budget_us = WholeMicroseconds(budget);
  }
  return options->Validate();
}

void DeclareSelectRenames(Args* args) {
  args->Rename("mode", "pick");
  args->Rename("budget-us", "budget", "us");
}

Result<MotionPoint> ParseMotionPoint(const std::string& text) {
  MotionPoint point{text, std::nullopt};
  size_t at = text.rfind('@');
  if (at != std::string::npos && at + 1 < text.size() &&
      text.find_first_not_of("0123456789", at + 1) == std::string::npos) {
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t frame, ParseUnsigned(text.substr(at + 1), "--after FRAME"));
    if (frame > std::numeric_limits<uint32_t>::max()) {
      return Status::InvalidArgument("--after " + text + ": the frame is too large");
    }
    point.key = text.substr(0, at);
    point.frame = static_cast<uint32_t>(frame);
  }
  if (point.key.empty()) return Status::InvalidArgument("--after needs a motion key");
  return point;
}

}  // namespace mocapdb::cli
