#pragma once
// The workers a master has heard from: who they are (from RegisterWorker) and when they last
// called. What each one holds and has delivered comes from the scheduler (workerActivity).
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "scheduler/scheduler.h"
#include "tessera/v1/farm.pb.h"

namespace tessera::node {

class WorkerRegistry {
 public:
  void registered(const std::string& workerId, const v1::RegisterWorkerRequest& request,
                  int64_t nowMs);
  // Any authenticated call. A worker that registered with an earlier run of the master is
  // added here with what is known of it: its id.
  void contact(const std::string& workerId, int64_t nowMs);

  // In order of first contact; a worker silent for longer than `lostAfterMs` is WORKER_LOST.
  std::vector<v1::WorkerStatus> list(const scheduler::Scheduler& scheduler, int64_t nowMs,
                                     int64_t lostAfterMs) const;

 private:
  struct Entry {
    v1::WorkerStatus status;  // identity and times; state and tasks are filled in by list()
    uint64_t order = 0;
  };
  Entry& entryLocked(const std::string& workerId);

  mutable std::mutex mutex_;
  std::map<std::string, Entry> workers_;
  uint64_t nextOrder_ = 0;
};

}  // namespace tessera::node
