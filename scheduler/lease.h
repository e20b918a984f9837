#pragma once
// Proof that one worker may work on one task until a deadline. Results must carry it; a result
// whose lease expired, was cancelled or never existed is refused, so each tile is assembled once.
#include <cstdint>
#include <string>

#include "scheduler/task.h"

namespace tessera::scheduler {

struct Lease {
  std::string id;
  TaskId taskId = 0;
  std::string jobId;
  std::string workerId;
  int64_t deadlineMs = 0;
  int64_t grantedMs = 0;  // in memory only: how long the task has run, for backup leases
};

}  // namespace tessera::scheduler
