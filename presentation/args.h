// The argument parser the subcommands share, over CLI11 (Debian libcli11-dev):
// positional arguments, `--flag`, `--name VALUE` and `--name=VALUE`, `--`
// ending the options. Unknown options are an error naming the nearest known
// one. The values' meaning (numbers, ranges, durations) is option_values.h's.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mocapdb/status.h"
#include "presentation/option_values.h"

namespace mocapdb::cli {

class Args {
 public:
  // `flags` take no value; `options` take one value (repeatable: the last wins,
  // all are kept in Values()). `--help`/`-h` is always accepted.
  Args(std::set<std::string> flags, std::set<std::string> options)
      : flags_(std::move(flags)), options_(std::move(options)) {}

  // Parses once; the errors name the option ("--k needs a value").
  Status Parse(const std::vector<std::string>& args);

  bool help() const { return help_; }
  bool Has(const std::string& name) const;  // a flag given, or an option given
  std::optional<std::string> Value(const std::string& name) const;
  std::vector<std::string> Values(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

  // An option that takes several values up to the next option, such as
  // `--queries Q1 Q2 Q3`: declare it in `multi`.
  void AllowMulti(std::string name) { multi_.insert(std::move(name)); }
  // Accepts the old spelling `--old_name` of the option or flag `new_name`
  // (spec/cli.md, "Renamed"); each use is listed in deprecated(). An old
  // option whose values carried no unit gets `unit` appended to each
  // (`--budget-us 500` reads as `--budget 500us`).
  void Rename(std::string old_name, std::string new_name, std::string unit = "") {
    renamed_.emplace(std::move(old_name), Renamed{std::move(new_name), std::move(unit)});
  }
  // "--old is now --new" for each old spelling given.
  const std::vector<std::string>& deprecated() const { return deprecated_; }

 private:
  struct Renamed {
    std::string name;
    std::string unit;
  };
  // The message for an argument CLI11 refused, in the words of the option.
  std::string MismatchMessage(const std::vector<std::string>& args,
                              const std::string& fallback) const;
  Status TakePositional(const std::vector<std::string>& remaining);
  bool IsFlag(const std::string& name) const;

  std::set<std::string> flags_;
  std::set<std::string> options_;
  std::set<std::string> multi_;
  std::map<std::string, Renamed> renamed_;
  std::vector<std::string> deprecated_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

// The --frames option of `args` parsed by ParseFrameRange, or every frame without it.
Result<FrameRange> ParseFramesOption(const Args& args, uint32_t frame_count);
// The syntax of the --frames option alone (A:B, numbers, A <= B), checked
// before anything is opened: a malformed option is a usage error (exit 2),
// one out of range for the motion found later is not.
Status CheckFramesSyntax(const Args& args);

// Prints "mocapdb <command>: <status message>" to stderr and returns 1.
int Fail(const std::string& command, const Status& status);
// Prints "mocapdb <command>: <message>" and "see 'mocapdb <command> --help'" to
// stderr and returns 2: the cause stays on screen, the help is one command away.
int UsageError(const std::string& command, const std::string& message);

// The start every subcommand shares: parses `argv` into *args. Returns the exit
// status when the subcommand ends here: UsageError's 2 for arguments that do
// not parse, 0 for --help (after printing `usage` to stdout). Returns nullopt
// when the subcommand goes on.
std::optional<int> ParseArgsOrExit(const std::string& command, const char* usage,
                                   const std::vector<std::string>& argv, Args* args);

}  // namespace mocapdb::cli
