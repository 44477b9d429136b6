#include "tests/interchange/gltf_validator_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

namespace mocapdb::testing {

CommandResult RunProgram(const std::vector<std::string>& args) {
  CommandResult result;
  TempDir capture;
  const std::filesystem::path out_path = capture / "out", err_path = capture / "err";
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* out = std::freopen(out_path.c_str(), "w", stdout);
    FILE* err = std::freopen(err_path.c_str(), "w", stderr);
    if (out == nullptr || err == nullptr) _exit(127);
    std::vector<char*> argv;
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = ReadFileOrDie(out_path);
  result.err = ReadFileOrDie(err_path);
  return result;
}

ValidatorReport ValidateGltf(const std::vector<std::filesystem::path>& files) {
  std::vector<std::string> argv = {
      "node",
      (std::filesystem::path(MOCAPDB_SOURCE_DIR) / "tests/interchange/gltf_validate.js").string()};
  for (const auto& file : files) argv.push_back(file.string());
  const CommandResult run = RunProgram(argv);
  ValidatorReport report;
  if (run.exit_code == 127) {
    report.text = "node is not installed (scripts/install-deps): glTF validation skipped";
    return report;
  }
  if (run.exit_code == 77) {
    report.text = run.err;
    return report;
  }
  report.available = true;
  report.clean = run.exit_code == 0;
  report.text = run.out + run.err;
  return report;
}

}  // namespace mocapdb::testing
