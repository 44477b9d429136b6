// Fault injection at the file-I/O layer, for tests (leveldb's fault-injection
// Env, reduced to one counter). Every call that changes a file on disk (a
// write, an fsync/fdatasync, a truncate, a rename or link, a create) first
// asks FileFaultPoint(); a test arms one fault, and the n-th such call then
// either fails with a chosen errno or ends the process with _exit (a kill at
// a deterministic point: the page cache keeps what was written before, as
// after SIGKILL).
//
// Disarmed (the default) the check is one relaxed atomic load. Thread-safe.
#pragma once

#include <cstdint>

namespace mocapdb {

enum class FileOp : uint8_t { kCreate, kWrite, kSync, kTruncate, kRename };

struct FileFault {
  enum class Action : uint8_t { kFailWithErrno, kExitProcess };
  // 0-based: the fault hits the call numbered `at_call` among the calls counted
  // since arming (every FileOp counts).
  uint64_t at_call = 0;
  Action action = Action::kFailWithErrno;
  int error = 0;      // kFailWithErrno: the errno the call fails with
  int exit_code = 0;  // kExitProcess: the _exit status

  static FileFault FailWith(uint64_t at_call, int error) {
    return FileFault{at_call, Action::kFailWithErrno, error, 0};
  }
  static FileFault ExitWith(uint64_t at_call, int exit_code) {
    return FileFault{at_call, Action::kExitProcess, 0, exit_code};
  }
};

// Arms `fault` (replacing any armed one) and resets the call counter.
void ArmFileFault(const FileFault& fault);
void DisarmFileFault();
// The number of counted calls since the last ArmFileFault (also when disarmed
// after it), so a test can learn how many points a run has.
uint64_t FileCallsCounted();

// Called before every file-changing system call. Returns 0 to go ahead, or
// the errno to fail with; does not return under kExitProcess.
int FileFaultPoint(FileOp op);

}  // namespace mocapdb
