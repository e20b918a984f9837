#pragma once
// What the scheduler has done since it started, and its tasks by kind and state: plain numbers
// the master's /metrics exports (the metrics library stays outside the scheduler).
#include <cstdint>
#include <map>
#include <utility>

#include "scheduler/task.h"

namespace tessera::scheduler {

struct SchedulerCounters {
  uint64_t tilesAccepted = 0;   // tile results accepted (a tile rendered again counts again)
  uint64_t leaseExpiries = 0;   // leases that ran out with no result and no heartbeat
  uint64_t failedAttempts = 0;  // attempts charged to their task: failures and lost leases
  uint64_t retries = 0;         // of those, the ones whose task went back to the queue
  uint64_t tasksFailed = 0;     // tasks out of attempts (their job failed)
};

// Tasks of the jobs the scheduler remembers, by kind and state. Tasks of an ended job are
// counted only when done or failed: the others will not run.
using TaskCounts = std::map<std::pair<TaskKind, TaskState>, uint64_t>;

}  // namespace tessera::scheduler
