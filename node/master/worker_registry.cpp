#include "node/master/worker_registry.h"

#include <algorithm>

namespace tessera::node {

WorkerRegistry::Entry& WorkerRegistry::entryLocked(const std::string& workerId) {
  auto [it, added] = workers_.try_emplace(workerId);
  if (added) {
    it->second.order = nextOrder_++;
    it->second.status.set_worker_id(workerId);
  }
  return it->second;
}

void WorkerRegistry::registered(const std::string& workerId,
                                const v1::RegisterWorkerRequest& request, int64_t nowMs) {
  std::lock_guard lock(mutex_);
  Entry& entry = entryLocked(workerId);
  entry.status.set_hostname(request.hostname());
  entry.status.set_threads(request.threads());
  entry.status.set_registered_unix_ms(nowMs);
  entry.status.set_last_heartbeat_unix_ms(nowMs);
}

void WorkerRegistry::contact(const std::string& workerId, int64_t nowMs) {
  if (workerId.empty()) return;
  std::lock_guard lock(mutex_);
  entryLocked(workerId).status.set_last_heartbeat_unix_ms(nowMs);
}

std::vector<v1::WorkerStatus> WorkerRegistry::list(const scheduler::Scheduler& scheduler,
                                                   int64_t nowMs, int64_t lostAfterMs) const {
  std::vector<std::pair<uint64_t, v1::WorkerStatus>> ordered;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, entry] : workers_) ordered.emplace_back(entry.order, entry.status);
  }
  std::sort(ordered.begin(), ordered.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  const auto activity = scheduler.workerActivity();
  std::vector<v1::WorkerStatus> all;
  for (auto& [order, worker] : ordered) {
    if (auto it = activity.find(worker.worker_id()); it != activity.end()) {
      worker.set_tiles_done(it->second.tilesDone);
      for (const auto& held : it->second.leased) {
        auto* task = worker.add_current_tasks();
        task->set_job_id(held.task.jobId);
        task->set_task_id(held.task.id);
        task->set_frame(held.task.frame);
        task->set_tile(held.tile);
      }
    }
    if (nowMs - worker.last_heartbeat_unix_ms() > lostAfterMs)
      worker.set_state(v1::WORKER_LOST);
    else
      worker.set_state(worker.current_tasks_size() > 0 ? v1::WORKER_BUSY : v1::WORKER_IDLE);
    all.push_back(std::move(worker));
  }
  return all;
}

}  // namespace tessera::node
