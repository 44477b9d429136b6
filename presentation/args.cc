#include "presentation/args.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>

#include "presentation/did_you_mean.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {

namespace {

// CLI11 reads "--name=" as "--name" followed by its value in the next
// argument; here an empty value is meant, as "--name ''" says.
std::vector<std::string> EmptyValuesSplit(const std::vector<std::string>& args) {
  std::vector<std::string> split;
  for (const std::string& arg : args) {
    if (arg.size() > 3 && arg.compare(0, 2, "--") == 0 && arg.back() == '=') {
      split.push_back(arg.substr(0, arg.size() - 1));
      split.emplace_back();
    } else {
      split.push_back(arg);
    }
  }
  return split;
}

// The option name of "--name" or "--name=value"; "" for anything else.
std::string OptionName(const std::string& arg) {
  if (arg.size() <= 2 || arg.compare(0, 2, "--") != 0) return "";
  return arg.substr(2, arg.find('=') - 2);
}

}  // namespace

bool Args::IsFlag(const std::string& name) const {
  auto renamed = renamed_.find(name);
  return flags_.count(renamed == renamed_.end() ? name : renamed->second.name) > 0;
}

Status Args::Parse(const std::vector<std::string>& args) {
  CLI::App app;
  app.set_help_flag();  // --help prints the subcommand's own usage text (ParseArgsOrExit)
  app.allow_extras();   // positional arguments, and unknown options named below
  CLI::Option* help = app.add_flag("-h,--help");
  std::map<const CLI::Option*, std::string> name_of;
  auto declare = [&](const std::string& name) {
    CLI::Option* option = nullptr;
    if (IsFlag(name)) {
      option = app.add_flag("--" + name)->disable_flag_override();
    } else {
      option = app.add_option("--" + name)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      const auto renamed = renamed_.find(name);
      if (multi_.count(renamed == renamed_.end() ? name : renamed->second.name)) {
        option->expected(-1);  // one or more, up to the next option
      }
    }
    name_of[option] = name;
  };
  for (const std::string& name : flags_) declare(name);
  for (const std::string& name : options_) declare(name);
  for (const auto& [old_name, renamed] : renamed_) declare(old_name);

  std::vector<std::string> reversed = EmptyValuesSplit(args);
  std::reverse(reversed.begin(), reversed.end());  // CLI11 takes its arguments from the back
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& error) {
    return Status::InvalidArgument(MismatchMessage(args, error.what()));
  }
  help_ = help->count() > 0;

  // parse_order() lists an option once per value, in the order given: each
  // value, the old spellings' included, lands in its option's list in order.
  std::map<const CLI::Option*, size_t> taken;
  for (const CLI::Option* option : app.parse_order()) {
    auto named = name_of.find(option);
    if (named == name_of.end()) continue;  // --help
    std::string name = named->second;
    const std::vector<std::string>& results = option->results();
    const size_t index = taken[option]++;
    std::string value = index < results.size() ? results[index] : "";
    if (auto renamed = renamed_.find(name); renamed != renamed_.end()) {
      const std::string& unit = renamed->second.unit;
      deprecated_.push_back(unit.empty() ? "--" + name + " is now --" + renamed->second.name
                                         : "--" + name + " " + value + " is now --" +
                                               renamed->second.name + " " + value + unit);
      name = renamed->second.name;
      value += unit;
    }
    std::vector<std::string>& values = values_[name];
    if (!IsFlag(name)) values.push_back(std::move(value));
  }
  return TakePositional(app.remaining());
}

Status Args::TakePositional(const std::vector<std::string>& remaining) {
  bool options_ended = false;
  for (const std::string& arg : remaining) {
    if (arg == "--" && !options_ended) {
      options_ended = true;
      continue;
    }
    const std::string name = options_ended ? "" : OptionName(arg);
    if (!name.empty()) {
      std::vector<std::string> known(flags_.begin(), flags_.end());
      known.insert(known.end(), options_.begin(), options_.end());
      known.push_back("help");
      return Status::InvalidArgument("unknown option --" + name + DidYouMean(name, known, "--"));
    }
    positional_.push_back(arg);
  }
  return Status::Ok();
}

std::string Args::MismatchMessage(const std::vector<std::string>& args,
                                  const std::string& fallback) const {
  // CLI11 refuses two things here: a flag given a value, and an option
  // whose value is missing (the arguments ran out after it).
  for (const std::string& arg : args) {
    const std::string name = OptionName(arg);
    if (!name.empty() && IsFlag(name) && arg.find('=') != std::string::npos) {
      return "--" + name + " takes no value";
    }
  }
  if (!args.empty()) {
    const std::string name = OptionName(args.back());
    if (!name.empty() && !IsFlag(name)) return "--" + name + " needs a value";
  }
  return fallback;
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
