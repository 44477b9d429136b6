#include "base/fault_injection.h"

#include <unistd.h>

#include <atomic>

namespace mocapdb {
namespace {

std::atomic<bool> armed{false};
std::atomic<bool> counting{false};
std::atomic<uint64_t> calls{0};
FileFault fault;  // written only while disarmed

}  // namespace

void ArmFileFault(const FileFault& new_fault) {
  armed.store(false);
  fault = new_fault;
  calls.store(0);
  counting.store(true);
  armed.store(true);
}

void DisarmFileFault() { armed.store(false); }

uint64_t FileCallsCounted() { return calls.load(); }

int FileFaultPoint(FileOp) {
  if (!counting.load(std::memory_order_relaxed)) return 0;
  const uint64_t call = calls.fetch_add(1);
  if (!armed.load() || call != fault.at_call) return 0;
  if (fault.action == FileFault::Action::kExitProcess) _exit(fault.exit_code);
  return fault.error;
}

}  // namespace mocapdb
