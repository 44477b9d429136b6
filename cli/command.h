// The subcommand registry of the `mocapdb` command. Each cmd_*.cc defines one
// subcommand and registers it with MOCAPDB_COMMAND; main.cc dispatches.
//
// A subcommand returns the process exit status: 0 on success, 1 on an error in
// the input or the database (after printing "mocapdb NAME: message" to stderr),
// 2 on a usage error.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace mocapdb::cli {

using CommandFn = int (*)(const std::vector<std::string>& args);

struct Command {
  std::string_view name;
  std::string_view summary;  // one line for `mocapdb --help`
  CommandFn run;             // args exclude the program and subcommand names
};

// Adds a command to the registry; used by MOCAPDB_COMMAND.
bool RegisterCommand(Command command);
const std::vector<Command>& Commands();

}  // namespace mocapdb::cli

#define MOCAPDB_COMMAND(ident, name, summary, fn) \
  static const bool mocapdb_registered_##ident =  \
      ::mocapdb::cli::RegisterCommand({name, summary, fn})
