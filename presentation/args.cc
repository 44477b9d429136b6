#include "presentation/args.h"

#include <charconv>
#include <cstdio>

#include "presentation/did_you_mean.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {

Status Args::Parse(const std::vector<std::string>& args) {
  std::string pending_multi;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      help_ = true;
      continue;
    }
    if (arg.size() > 2 && arg.compare(0, 2, "--") == 0) {
      pending_multi.clear();
      std::string name = arg.substr(2);
      std::optional<std::string> inline_value;
      if (size_t eq = name.find('='); eq != std::string::npos) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (auto renamed = renamed_.find(name); renamed != renamed_.end()) {
        deprecated_.push_back("--" + name + " is now --" + renamed->second);
        name = renamed->second;
      }
      if (flags_.count(name)) {
        if (inline_value) return Status::InvalidArgument("--" + name + " takes no value");
        values_[name];
        continue;
      }
      if (!options_.count(name)) {
        std::vector<std::string> known(flags_.begin(), flags_.end());
        known.insert(known.end(), options_.begin(), options_.end());
        known.push_back("help");
        return Status::InvalidArgument("unknown option --" + name + DidYouMean(name, known, "--"));
      }
      if (inline_value) {
        values_[name].push_back(*inline_value);
      } else if (i + 1 < args.size()) {
        values_[name].push_back(args[++i]);
      } else {
        return Status::InvalidArgument("--" + name + " needs a value");
      }
      if (multi_.count(name)) pending_multi = name;
      continue;
    }
    if (!pending_multi.empty()) {
      values_[pending_multi].push_back(arg);
      continue;
    }
    positional_.push_back(arg);
  }
  return Status::Ok();
}

bool Args::Has(const std::string& name) const { return values_.count(name) > 0; }

std::optional<std::string> Args::Value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::Values(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

Result<uint64_t> ParseUnsigned(const std::string& text, const std::string& what) {
  uint64_t value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
    return Status::InvalidArgument(what + ": '" + text + "' is not a non-negative integer");
  }
  return value;
}

Result<double> ParseDouble(const std::string& text, const std::string& what) {
  double value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
    return Status::InvalidArgument(what + ": '" + text + "' is not a number");
  }
  return value;
}

Result<FrameRange> ParseFrameRange(const std::string& text, uint32_t frame_count) {
  size_t colon = text.find(':');
  if (colon == std::string::npos) {
    return Status::InvalidArgument("--frames '" + text + "': expected A:B (0-based, half-open)");
  }
  FrameRange range{0, frame_count};
  std::string first = text.substr(0, colon);
  std::string second = text.substr(colon + 1);
  if (!first.empty()) {
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t begin, ParseUnsigned(first, "--frames start"));
    if (begin > frame_count) begin = frame_count + uint64_t{1};
    range.begin = static_cast<uint32_t>(std::min<uint64_t>(begin, UINT32_MAX));
  }
  if (!second.empty()) {
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t end, ParseUnsigned(second, "--frames end"));
    range.end = static_cast<uint32_t>(std::min<uint64_t>(end, UINT32_MAX));
  }
  if (range.begin > range.end || range.end > frame_count) {
    return Status::InvalidArgument("--frames " + text + ": out of range for a motion of " +
                                   std::to_string(frame_count) + " frames");
  }
  return range;
}

Result<FrameRange> ParseFramesOption(const Args& args, uint32_t frame_count) {
  if (std::optional<std::string> text = args.Value("frames")) {
    return ParseFrameRange(*text, frame_count);
  }
  return FrameRange{0, frame_count};
}

Status CheckFramesSyntax(const Args& args) {
  if (std::optional<std::string> text = args.Value("frames")) {
    return ParseFrameRange(*text, UINT32_MAX).status();
  }
  return Status::Ok();
}

int Fail(const std::string& command, const Status& status) {
  std::fprintf(stderr, "mocapdb %s: %s\n", command.c_str(),
               PrintableLines(status.message()).c_str());
  return 1;
}

int UsageError(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "mocapdb %s: %s\nsee 'mocapdb %s --help'\n", command.c_str(),
               PrintableLines(message).c_str(), command.c_str());
  return 2;
}

std::optional<int> ParseArgsOrExit(const std::string& command, const char* usage,
                                   const std::vector<std::string>& argv, Args* args) {
  if (Status status = args->Parse(argv); !status.ok()) {
    return UsageError(command, std::string(status.message()));
  }
  if (args->help()) {
    std::fputs(usage, stdout);
    return 0;
  }
  for (const std::string& note : args->deprecated()) {
    std::fprintf(stderr, "mocapdb %s: warning: %s (the old spelling will be removed)\n",
                 command.c_str(), note.c_str());
  }
  return std::nullopt;
}

}  // namespace mocapdb::cli
