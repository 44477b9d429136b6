// A small argument parser shared by the subcommands: positional arguments,
// `--flag`, `--name VALUE` and `--name=VALUE`. Unknown options are an error.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb::cli {

class Args {
 public:
  // `flags` take no value; `options` take one value (repeatable: the last wins,
  // all are kept in Values()). `--help`/`-h` is always accepted.
  Args(std::set<std::string> flags, std::set<std::string> options)
      : flags_(std::move(flags)), options_(std::move(options)) {}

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
  // (spec/cli.md, "Renamed"); each use is listed in deprecated().
  void Rename(std::string old_name, std::string new_name) {
    renamed_.emplace(std::move(old_name), std::move(new_name));
  }
  // "--old is now --new" for each old spelling given.
  const std::vector<std::string>& deprecated() const { return deprecated_; }

 private:
  std::set<std::string> flags_;
  std::set<std::string> options_;
  std::set<std::string> multi_;
  std::map<std::string, std::string> renamed_;
  std::vector<std::string> deprecated_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

// Parses "A:B" (0-based, half-open; "A:" means to the end, ":B" from 0) against
// a motion of frame_count frames. Errors name the argument.
Result<FrameRange> ParseFrameRange(const std::string& text, uint32_t frame_count);
// The --frames option of `args` parsed as above, or every frame without it.
Result<FrameRange> ParseFramesOption(const Args& args, uint32_t frame_count);
// The syntax of the --frames option alone (A:B, numbers, A <= B), checked
// before anything is opened: a malformed option is a usage error (exit 2),
// one out of range for the motion found later is not.
Status CheckFramesSyntax(const Args& args);

// Parses a non-negative integer or a floating-point number; errors name `what`.
Result<uint64_t> ParseUnsigned(const std::string& text, const std::string& what);
Result<double> ParseDouble(const std::string& text, const std::string& what);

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
