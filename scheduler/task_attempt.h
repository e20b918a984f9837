#pragma once
// One try of a task as the master saw it, for `tessera status JOB --tasks`. Kept in memory only:
// after a restart a task keeps its stored attempt count and last error, not this history.
#include <cstdint>
#include <string>

namespace tessera::scheduler {

struct TaskAttempt {
  std::string workerId;  // empty for the master's assembly
  int64_t startedMs = 0;
  int64_t endedMs = 0;  // 0 while running
  std::string outcome;  // running, done, failed, expired, stopped, superseded
  std::string error;
  std::string leaseId;  // matches the attempt to its lease (a backup lease runs alongside)
};

}  // namespace tessera::scheduler
