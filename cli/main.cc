// mocapdb: the command-line program. `mocapdb --help` lists the subcommands;
// `mocapdb SUBCOMMAND --help` describes one.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "cli/command.h"
#include "presentation/did_you_mean.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {

std::vector<Command>& Registry() {
  static std::vector<Command> commands;
  return commands;
}

bool RegisterCommand(Command command) {
  Registry().push_back(command);
  return true;
}

const std::vector<Command>& Commands() {
  std::sort(Registry().begin(), Registry().end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  return Registry();
}

namespace {

void PrintUsage(FILE* out) {
  std::fprintf(out, "usage: mocapdb SUBCOMMAND [ARGS...] | --version\n\nSubcommands:\n");
  for (const Command& command : Commands()) {
    std::fprintf(out, "  %-11.*s %.*s\n", static_cast<int>(command.name.size()),
                 command.name.data(), static_cast<int>(command.summary.size()),
                 command.summary.data());
  }
  std::fprintf(out, "\n`mocapdb SUBCOMMAND --help` describes one.\n");
}

}  // namespace
}  // namespace mocapdb::cli

int main(int argc, char** argv) {
  using namespace mocapdb::cli;
  if (argc < 2) {
    PrintUsage(stderr);
    return 2;
  }
  std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(stdout);
    return 0;
  }
  if (name == "--version" || name == "version") {
    std::printf("mocapdb %s\n", MOCAPDB_VERSION);  // CMake's project VERSION
    return 0;
  }
  // Renamed subcommands (spec/cli.md, "Renamed"): the old name still runs the new one.
  static constexpr std::pair<std::string_view, std::string_view> kRenamed[] = {
      {"synth", "generate"}};
  for (const auto& [old_name, new_name] : kRenamed) {
    if (name != old_name) continue;
    std::fprintf(stderr, "mocapdb: warning: '%s' is now '%s' (the old name will be removed)\n",
                 name.c_str(), std::string(new_name).c_str());
    name = new_name;
  }
  for (const Command& command : Commands()) {
    if (command.name != name) continue;
    // The last line of defence: every path of every command returns a Status
    // (an input too large, a request too large for memory included), so an
    // exception here is a defect; it still ends as an error, never an abort.
    try {
      std::vector<std::string> args(argv + 2, argv + argc);
      return command.run(args);
    } catch (const std::bad_alloc&) {
      // The command did not say what it was reading or making: its arguments do (the files).
      std::string command_line = name;
      for (int i = 2; i < argc; ++i) command_line += std::string(" ") + argv[i];
      constexpr size_t kShown = 400;
      if (command_line.size() > kShown) command_line = command_line.substr(0, kShown) + " ...";
      std::fprintf(stderr, "mocapdb %s: out of memory running `mocapdb %s`\n", name.c_str(),
                   Printable(command_line).c_str());
    } catch (const std::exception& error) {
      std::fprintf(stderr, "mocapdb %s: internal error: %s\n", name.c_str(), error.what());
    } catch (...) {
      std::fprintf(stderr, "mocapdb %s: internal error\n", name.c_str());
    }
    return 1;
  }
  std::vector<std::string> names;
  for (const Command& command : Commands()) names.emplace_back(command.name);
  std::fprintf(stderr, "mocapdb: unknown subcommand '%s'%s\nsee 'mocapdb --help'\n", name.c_str(),
               DidYouMean(name, names).c_str());
  return 2;
}
