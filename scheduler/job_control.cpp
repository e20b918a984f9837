// Job control on the scheduler: pause and resume, requeue, priority, and the views of tasks,
// attempts and workers' leases behind `tessera status --tasks` and `tessera workers`. None of
// these drops a finished tile: a requeued tile's old result stays spooled until the new one is
// accepted, and an assembled frame stays in place until its reassembly replaces it.
#include <fmt/format.h>

#include <algorithm>

#include "scheduler/output_pattern.h"
#include "scheduler/scheduler.h"

namespace tessera::scheduler {
namespace {

bool isEnded(v1::JobState state) {
  return state == v1::JOB_DONE || state == v1::JOB_FAILED || state == v1::JOB_CANCELLED;
}

std::string stateName(v1::JobState state) {
  return v1::JobState_Name(state).substr(4);  // without "JOB_"
}

constexpr size_t kAttemptsKeptPerTask = 8;

}  // namespace

v1::JobStatus Scheduler::pause(const std::string& jobId) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  JobEntry& job = entry(jobId);
  if (!isEnded(job.record.state) && job.record.state != v1::JOB_PAUSED) {
    StoreBatch batch(store_);
    job.record.state = v1::JOB_PAUSED;
    if (store_) store_->updateJobState(jobId, v1::JOB_PAUSED, job.record.error);
    notifyChange();
  }
  return statusLocked(job);
}

v1::JobStatus Scheduler::resume(const std::string& jobId) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  JobEntry& job = entry(jobId);
  if (job.record.state == v1::JOB_PAUSED) {
    StoreBatch batch(store_);
    job.record.state = job.tilesDone > 0 || job.framesDone > 0 || job.running > 0 ? v1::JOB_RUNNING
                                                                                  : v1::JOB_QUEUED;
    if (store_) store_->updateJobState(jobId, job.record.state, job.record.error);
    notifyChange();
  }
  return statusLocked(job);
}

uint32_t Scheduler::tileIndexLocked(const Task& task) const {
  const JobRecord& record = entry(task.jobId).record;
  const int columns = (record.width + record.tileSize - 1) / record.tileSize;
  return static_cast<uint32_t>((task.y0 / record.tileSize) * columns + task.x0 / record.tileSize);
}

std::vector<TaskId> Scheduler::requeueTilesLocked(const JobEntry& job,
                                                  const RequeueTarget& target) const {
  const std::string& jobId = job.record.id;
  if (target.taskId) {
    if (target.frame || target.tile)
      throw InvalidControl("task_id: give either task_id or frame (with or without tile)");
    auto it = tasks_.find(*target.taskId);
    if (it == tasks_.end() || it->second.jobId != jobId || it->second.kind != TaskKind::Tile)
      throw InvalidControl(
          fmt::format("task_id: job {} has no tile task {} (see tessera status {} --tasks)", jobId,
                      *target.taskId, jobId));
    return {*target.taskId};
  }
  if (!target.frame) throw InvalidControl("frame: give the frame to render again (or task_id)");
  const std::vector<int> frames = job.record.frameList();
  if (std::find(frames.begin(), frames.end(), *target.frame) == frames.end())
    throw InvalidControl(fmt::format("frame: job {} has no frame {} (its frames: {} from {} to {})",
                                     jobId, *target.frame, frames.size(), job.record.frameStart,
                                     job.record.frameEnd));
  std::vector<TaskId> tiles;
  for (const auto& [id, task] : tasks_)
    if (task.jobId == jobId && task.kind == TaskKind::Tile && task.frame == *target.frame)
      tiles.push_back(id);
  std::sort(tiles.begin(), tiles.end());
  if (!target.tile) return tiles;
  for (TaskId id : tiles)
    if (tileIndexLocked(tasks_.at(id)) == *target.tile) return {id};
  throw InvalidControl(fmt::format("tile: frame {} of job {} has tiles 0 to {}, not {}",
                                   *target.frame, jobId, tiles.size() - 1, *target.tile));
}

int Scheduler::requeue(const std::string& jobId, const RequeueTarget& target) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  JobEntry& job = entry(jobId);
  const std::vector<TaskId> tiles = requeueTilesLocked(job, target);
  if (job.record.state == v1::JOB_FAILED || job.record.state == v1::JOB_CANCELLED)
    throw ControlRefused(fmt::format("job {} is {}: retry it to put it back to work", jobId,
                                     stateName(job.record.state)));
  // An assembly under way reads the spool right now; requeueing under it would mix results.
  for (TaskId id : tiles)
    for (TaskId dependent : dependents_[id])
      if (tasks_.at(dependent).state == TaskState::Leased)
        throw ControlRefused(
            fmt::format("frame {} of job {} is being assembled; requeue it once that is done",
                        tasks_.at(id).frame, jobId));
  StoreBatch batch(store_);
  int requeued = 0;
  // Pushed to the front in reverse, so the tiles render first and in graph order.
  for (auto it = tiles.rbegin(); it != tiles.rend(); ++it) {
    Task& tile = tasks_.at(*it);
    if (tile.state != TaskState::Done) continue;  // queued or running already
    tile.state = TaskState::Ready;
    tile.attempts = 0;
    tile.notBeforeMs = 0;
    if (store_) store_->updateTask(tile);
    job.tilesDone--;
    job.ready.push_front(tile.id);
    ++requeued;
    for (TaskId dependentId : dependents_[tile.id]) {
      ++pendingDependencies_[dependentId];
      Task& assembly = tasks_.at(dependentId);
      if (assembly.state == TaskState::Done) {
        job.framesDone--;
        job.assembliesLeft++;
        const std::string output = framePath(job.record.spec.output_pattern(), assembly.frame,
                                             job.record.frameCount() > 1);
        auto at = std::find(job.outputs.begin(), job.outputs.end(), output);
        if (at != job.outputs.end()) job.outputs.erase(at);
      } else if (assembly.state == TaskState::Ready) {
        std::erase(assemblyReady_, assembly.id);
      }
      if (assembly.state != TaskState::Waiting) {
        assembly.state = TaskState::Waiting;
        assembly.attempts = 0;
        if (store_) store_->updateTask(assembly);
      }
    }
  }
  if (requeued > 0 && job.record.state == v1::JOB_DONE) {
    job.record.state = v1::JOB_RUNNING;
    if (store_) store_->updateJobState(jobId, v1::JOB_RUNNING, "");
  }
  if (requeued > 0) notifyChange();
  return requeued;
}

v1::JobStatus Scheduler::setPriority(const std::string& jobId, uint32_t priority) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  JobEntry& job = entry(jobId);
  if (priority < 1 || priority > 100)
    throw InvalidControl(fmt::format("priority: {} is outside 1..100", priority));
  if (job.record.priority != priority) {
    StoreBatch batch(store_);
    job.record.priority = priority;
    if (store_) store_->updateJobPriority(jobId, priority);
    notifyChange();
  }
  return statusLocked(job);
}

std::vector<TaskView> Scheduler::tasksOf(const std::string& jobId, std::optional<int> frame) const {
  std::lock_guard lock(mutex_);
  const JobEntry& job = entry(jobId);
  if (frame) {
    const std::vector<int> frames = job.record.frameList();
    if (std::find(frames.begin(), frames.end(), *frame) == frames.end())
      throw InvalidControl(fmt::format("frame: job {} has no frame {}", jobId, *frame));
  }
  std::vector<TaskView> views;
  for (const auto& [id, task] : tasks_) {
    if (task.jobId != jobId || (frame && task.frame != *frame)) continue;
    TaskView view{task, task.kind == TaskKind::Tile ? tileIndexLocked(task) : 0, {}};
    if (auto attempts = attempts_.find(id); attempts != attempts_.end())
      view.history = attempts->second;
    views.push_back(std::move(view));
  }
  std::sort(views.begin(), views.end(),
            [](const TaskView& a, const TaskView& b) { return a.task.id < b.task.id; });
  return views;
}

std::map<std::string, WorkerActivity> Scheduler::workerActivity() const {
  std::lock_guard lock(mutex_);
  const int64_t now = clock_.nowMs();
  std::map<std::string, WorkerActivity> activity;
  for (const auto& [workerId, tiles] : tilesByWorker_) activity[workerId].tilesDone = tiles;
  for (const auto& [id, lease] : leases_) {
    if (lease.deadlineMs <= now) continue;
    const Task& task = tasks_.at(lease.taskId);
    activity[lease.workerId].leased.push_back({task, tileIndexLocked(task), {}});
  }
  for (auto& [workerId, worker] : activity)
    std::sort(worker.leased.begin(), worker.leased.end(),
              [](const TaskView& a, const TaskView& b) { return a.task.id < b.task.id; });
  return activity;
}

void Scheduler::beginAttempt(const Lease& lease) {
  auto& attempts = attempts_[lease.taskId];
  if (attempts.size() >= kAttemptsKeptPerTask) attempts.erase(attempts.begin());
  attempts.push_back({lease.workerId, clock_.nowMs(), 0, "running", "", lease.id});
}

void Scheduler::endAttempt(const Lease& lease, const std::string& reason) {
  const bool done = reason == "already completed";
  if (done && tasks_.at(lease.taskId).kind == TaskKind::Tile) tilesByWorker_[lease.workerId]++;
  auto it = attempts_.find(lease.taskId);
  if (it == attempts_.end()) return;
  for (auto attempt = it->second.rbegin(); attempt != it->second.rend(); ++attempt) {
    if (attempt->leaseId != lease.id) continue;
    attempt->endedMs = clock_.nowMs();
    attempt->outcome = done                    ? "done"
                       : reason == "job ended" ? "stopped"
                       : reason == "failed" || reason == "expired"
                           ? reason
                           : "superseded";  // another copy's result was accepted
    return;
  }
}

void Scheduler::noteAttemptError(const Task& task, const std::string& workerId,
                                 const std::string& error) {
  auto& attempts = attempts_[task.id];
  if (workerId.empty()) {  // the master's own assembly: no lease, so no attempt yet
    if (attempts.size() >= kAttemptsKeptPerTask) attempts.erase(attempts.begin());
    const int64_t now = clock_.nowMs();
    attempts.push_back({"", now, now, "failed", error, ""});
    return;
  }
  for (auto attempt = attempts.rbegin(); attempt != attempts.rend(); ++attempt)
    if (attempt->workerId == workerId && attempt->outcome != "running") {
      if (attempt->error.empty()) attempt->error = error;
      return;
    }
}

}  // namespace tessera::scheduler
