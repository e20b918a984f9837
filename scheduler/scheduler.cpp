#include "scheduler/scheduler.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "scheduler/output_pattern.h"
#include "scheduler/radiosity_task.h"
#include "scheduler/sample_pass_decision.h"
#include "scheduler/secure_random.h"
#include "scheduler/task_graph.h"

namespace tessera::scheduler {
namespace {

bool isFinal(v1::JobState state) {
  return state == v1::JOB_DONE || state == v1::JOB_FAILED || state == v1::JOB_CANCELLED;
}

// Ended-lease reasons are kept only to word refusals well; bound them.
constexpr size_t kMaxEndedLeases = 100000;

// The virtual time one lease costs a job of priority 1; a job of priority p pays this / p.
// lcm(1..16) * 5: exact for priorities 1..16, 20, 25, 50, 100 and many more; for the others
// rounding down shifts a share by under 1 / 36036. 2^64 / this is over 5 * 10^12 leases.
constexpr uint64_t kFairShareStride = 3603600;

}  // namespace

Scheduler::Scheduler(const Clock& clock, JobStore* store, SchedulerOptions options)
    : clock_(clock), store_(store), options_(options) {}

Scheduler::~Scheduler() {
  try {
    std::lock_guard lock(mutex_);
    storeLeases();
  } catch (const std::exception&) {
    // Out of memory while stopping: the leases are lost, and their tasks leased again later.
  }
}

Scheduler::JobEntry& Scheduler::entry(const std::string& jobId) {
  auto it = jobs_.find(jobId);
  if (it == jobs_.end()) throw JobNotFound("no job " + jobId);
  return it->second;
}

const Scheduler::JobEntry& Scheduler::entry(const std::string& jobId) const {
  auto it = jobs_.find(jobId);
  if (it == jobs_.end()) throw JobNotFound("no job " + jobId);
  return it->second;
}

void Scheduler::notifyChange() {
  ++changeCount_;
  changed_.notify_all();
}

void Scheduler::indexTask(const Task& task) {
  tasks_[task.id] = task;
  int pending = 0;
  for (TaskId dependency : task.dependencies) {
    dependents_[dependency].push_back(task.id);
    auto it = tasks_.find(dependency);
    if (it == tasks_.end() || it->second.state != TaskState::Done) ++pending;
  }
  pendingDependencies_[task.id] = pending;
}

void Scheduler::restore() {
  if (!store_) return;
  std::lock_guard lock(mutex_);
  StoredState stored = store_->load();
  const int64_t now = clock_.nowMs();
  StoreBatch batch(store_);
  for (auto& record : stored.jobs) {
    nextJobSeq_ = std::max(nextJobSeq_, record.seq + 1);
    jobOrder_.push_back(record.id);
    JobEntry& job = jobs_[record.id];
    job.record = std::move(record);
  }
  // Every task first, then the edges: a frame's assembly depends on sample passes added after
  // it, with higher ids.
  for (const Task& task : stored.tasks) {
    nextTaskId_ = std::max(nextTaskId_, task.id + 1);
    tasks_[task.id] = task;
  }
  for (const Task& task : stored.tasks) indexTask(task);
  std::set<TaskId> heldByLease;
  for (Lease& lease : stored.leases) {
    auto task = tasks_.find(lease.taskId);
    auto job = jobs_.find(lease.jobId);
    if (task == tasks_.end() || job == jobs_.end() || task->second.state != TaskState::Leased ||
        isFinal(job->second.record.state)) {
      store_->deleteLease(lease.id);
      continue;
    }
    // Give live workers a full lease period to reach the restarted master.
    lease.deadlineMs = std::max(lease.deadlineMs, now + options_.leaseDurationMs);
    lease.grantedMs = now;
    heldByLease.insert(lease.taskId);
    job->second.running++;
    expiryQueue_.push({lease.deadlineMs, lease.id});
    leasesOfTask_.emplace(lease.taskId, lease.id);
    leases_[lease.id] = lease;
  }
  for (const auto& [id, lease] : leases_)
    if (leasesOfTask_.count(lease.taskId) == 1) backupCandidates_.insert({lease.grantedMs, id});
  for (const Task& storedTask : stored.tasks) {
    auto jobIt = jobs_.find(storedTask.jobId);
    if (jobIt == jobs_.end()) continue;
    JobEntry& job = jobIt->second;
    Task& task = tasks_[storedTask.id];
    if (task.kind == TaskKind::Tile) {
      job.tilesTotal++;
      if (task.state == TaskState::Done) job.tilesDone++;
      if (task.sampleStart > 0) {
        job.samplePasses++;
        if (task.state == TaskState::Done) job.samplePassesDone++;
      }
    } else if (task.kind == TaskKind::Assembly) {
      if (task.state == TaskState::Done) {
        job.framesDone++;
        job.outputs.push_back(
            framePath(job.record.spec.output_pattern(), task.frame, job.record.frameCount() > 1));
      } else {
        job.assembliesLeft++;
      }
    }
    if (isFinal(job.record.state)) continue;
    if (task.state == TaskState::Leased && !heldByLease.count(task.id)) {
      task.state = TaskState::Ready;
      store_->updateTask(task);
    }
    if (task.state != TaskState::Ready) continue;
    if (task.kind == TaskKind::Assembly)
      assemblyReady_.push_back(task.id);
    else if (task.notBeforeMs > now)
      job.delayed.emplace(task.notBeforeMs, task.id);
    else
      job.ready.push_back(task.id);
  }
  notifyChange();
}

std::string Scheduler::submit(JobRecord record) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  record.seq = nextJobSeq_++;
  record.id = fmt::format("j-{}", record.seq);
  record.state = v1::JOB_QUEUED;
  record.submittedMs = clock_.nowMs();
  std::vector<Task> tasks = buildTaskGraph(record, nextTaskId_);
  if (store_) store_->insertJob(record, tasks);
  const std::string id = record.id;
  JobEntry& job = jobs_[id];
  job.record = std::move(record);
  jobOrder_.push_back(id);
  for (const Task& task : tasks) {
    indexTask(task);
    if (task.kind == TaskKind::Tile) {
      job.tilesTotal++;
      if (task.state == TaskState::Ready) job.ready.push_back(task.id);
    } else if (task.kind == TaskKind::Assembly) {
      job.assembliesLeft++;
    }
  }
  notifyChange();
  return id;
}

void Scheduler::promoteDelayed(JobEntry& job, int64_t now) {
  // Retries go first, so a frame with a failed tile is not held back behind later frames.
  while (!job.delayed.empty() && job.delayed.begin()->first <= now) {
    job.ready.push_front(job.delayed.begin()->second);
    job.delayed.erase(job.delayed.begin());
  }
}

std::string Scheduler::newLeaseId(TaskId taskId) {
  // 128 random bits: a lease id is the proof of a lease, so it must not be guessable.
  return fmt::format("l-{}-{}", taskId, secureRandomHex(16));
}

std::optional<LeaseGrant> Scheduler::lease(const std::string& workerId) {
  std::lock_guard lock(mutex_);
  const int64_t now = clock_.nowMs();
  expireLocked(now);
  lastSeen_[workerId] = now;
  const FairPick pick = pickFairShare(workerId, now);
  if (!pick.job) return backupLease(workerId, now);
  JobEntry* best = pick.job;
  best->virtualTime += kFairShareStride / std::max<uint32_t>(best->record.priority, 1);
  const auto picked = pick.task;
  Task& task = tasks_.at(*picked);
  best->ready.erase(picked);
  if (isRadiosityTask(task) && radiosityInfo(task).shooter())
    best->radiosityPartOf[workerId] = task.x1;
  StoreBatch batch(store_);
  task.state = TaskState::Leased;  // stored with its lease (see storeLeases)
  const Lease lease = grantLease(task, *best, workerId, now);
  if (best->record.state == v1::JOB_QUEUED) {
    best->record.state = v1::JOB_RUNNING;
    if (store_) store_->updateJobState(best->record.id, v1::JOB_RUNNING, "");
  }
  notifyChange();
  return LeaseGrant{lease, task};
}

// Weighted fair share (see JobEntry::virtualTime): the job this worker may take a task of with
// the smallest virtual time; earlier jobs win ties. Whether a job contends does not depend on
// the worker (a blocklist or a radiosity part kept for another worker only skips it here), so
// one worker's request does not reset the jobs it cannot serve. Two passes over the jobs.
Scheduler::FairPick Scheduler::pickFairShare(const std::string& workerId, int64_t now) {
  std::optional<uint64_t> least;  // over the jobs that were contending already
  for (const auto& jobId : jobOrder_) {
    JobEntry& job = jobs_.at(jobId);
    const bool active = !isFinal(job.record.state) && job.record.state != v1::JOB_PAUSED;
    if (active) promoteDelayed(job, now);
    const bool contending = active && !job.ready.empty();
    if (contending && job.contending)
      least = std::min(least.value_or(job.virtualTime), job.virtualTime);
    if (!contending) job.contending = false;
  }
  if (least) fairShareNow_ = std::max(fairShareNow_, *least);
  FairPick best;
  for (const auto& jobId : jobOrder_) {
    JobEntry& job = jobs_.at(jobId);
    if (isFinal(job.record.state) || job.record.state == v1::JOB_PAUSED) continue;
    if (!job.ready.empty() && !job.contending) {
      job.virtualTime = std::max(job.virtualTime, fairShareNow_);
      job.contending = true;
    }
    if (job.blocklist.count(workerId) && !liftBlocklistIfEveryWorkerIsOnIt(job, now)) continue;
    if (job.ready.empty()) continue;
    const auto task = pickReady(job, workerId, now);
    if (task == job.ready.end()) continue;
    if (!best.job || job.virtualTime < best.job->virtualTime) best = {&job, task};
  }
  return best;
}

// The front of the ready queue, except for radiosity shooter parts. A part holds the same
// patches in every round of a split, so the worker that shot it last has their form-factor rows
// cached: a worker gets its own part when that is ready, and a worker that already holds a lease
// of the job (its prefetching long poll) leaves parts that another worker shot last to that
// worker while it is alive. Without that, a prefetching worker took both parts of a round in one
// of three rounds and computed the other part's rows again. An idle worker takes any part, so a
// part whose worker died is still shot. end() when there is nothing this worker should take now.
std::deque<TaskId>::iterator Scheduler::pickReady(JobEntry& job, const std::string& workerId,
                                                  int64_t now) {
  const auto front = job.ready.begin();
  if (tasks_.at(*front).kind != TaskKind::Radiosity) return front;
  const auto isShooter = [&](const Task& task) {
    return isRadiosityTask(task) && radiosityInfo(task).shooter();
  };
  constexpr int kMaxLooks = 64;
  const auto own = job.radiosityPartOf.find(workerId);
  if (own != job.radiosityPartOf.end()) {
    int looks = 0;
    for (auto it = front; it != job.ready.end() && looks < kMaxLooks; ++it, ++looks) {
      const Task& task = tasks_.at(*it);
      if (isShooter(task) && task.x1 == own->second) return it;
    }
  }
  // Another worker that asked for work within a lease's time, so it is likely to come for it.
  const auto shotByAnother = [&](int part) {
    for (const auto& [worker, shot] : job.radiosityPartOf) {
      if (shot != part || worker == workerId) continue;
      const auto seen = lastSeen_.find(worker);
      if (seen != lastSeen_.end() && now - seen->second <= options_.leaseDurationMs) return true;
    }
    return false;
  };
  std::optional<bool> busy;  // this worker holds a lease of the job; looked up when needed
  int looks = 0;
  for (auto it = front; it != job.ready.end() && looks < kMaxLooks; ++it, ++looks) {
    const Task& task = tasks_.at(*it);
    if (!isShooter(task) || !shotByAnother(task.x1)) return it;
    if (!busy)
      busy = std::any_of(leases_.begin(), leases_.end(), [&](const auto& entry) {
        return entry.second.workerId == workerId && entry.second.jobId == job.record.id;
      });
    if (!*busy) return it;
  }
  return job.ready.end();
}

Lease Scheduler::grantLease(Task& task, JobEntry& job, const std::string& workerId, int64_t now) {
  Lease lease{
      newLeaseId(task.id), task.id, task.jobId, workerId, now + options_.leaseDurationMs, now};
  leases_[lease.id] = lease;
  expiryQueue_.push({lease.deadlineMs, lease.id});
  // A task with a backup is no candidate for another one.
  auto held = leasesOfTask_.find(task.id);
  if (held == leasesOfTask_.end())
    backupCandidates_.insert({now, lease.id});
  else
    backupCandidates_.erase({leases_.at(held->second).grantedMs, held->second});
  leasesOfTask_.emplace(task.id, lease.id);
  job.running++;
  if (job.firstLeaseMs < 0) {
    job.firstLeaseMs = now;
    job.tilesDoneAtFirstLease = job.tilesDone;
  }
  if (store_) leasesNotStored_.insert(lease.id);
  beginAttempt(lease);
  return lease;
}

// Only the oldest few candidates are looked at: the rest ran for less time.
std::optional<LeaseGrant> Scheduler::backupLease(const std::string& workerId, int64_t now) {
  if (options_.backupMinAgeMs <= 0) return std::nullopt;
  constexpr int kMaxLooks = 64;
  int looks = 0;
  for (auto it = backupCandidates_.begin(); it != backupCandidates_.end() && looks < kMaxLooks;
       ++it, ++looks) {
    const auto [grantedMs, leaseId] = *it;
    if (now - grantedMs < options_.backupMinAgeMs) return std::nullopt;
    const Lease& held = leases_.at(leaseId);
    JobEntry& job = jobs_.at(held.jobId);
    if (held.workerId == workerId || job.record.state == v1::JOB_PAUSED ||
        job.blocklist.count(workerId) || static_cast<double>(now - grantedMs) < job.meanTaskMs)
      continue;
    Task& task = tasks_.at(held.taskId);
    StoreBatch batch(store_);
    const Lease lease = grantLease(task, job, workerId, now);
    notifyChange();
    return LeaseGrant{lease, task};
  }
  return std::nullopt;
}

bool Scheduler::otherLeaseHolds(TaskId taskId) const {
  return leasesOfTask_.count(taskId) > 0;
}

// A blocklist that holds every worker seen lately would stall the job for good; then the
// failures were more likely the job's than the workers', and its attempt limit decides.
bool Scheduler::liftBlocklistIfEveryWorkerIsOnIt(JobEntry& job, int64_t now) {
  for (auto it = lastSeen_.begin(); it != lastSeen_.end();) {
    if (it->second < now - options_.leaseDurationMs) {
      it = lastSeen_.erase(it);
      continue;
    }
    if (!job.blocklist.count(it->first)) return false;
    ++it;
  }
  job.blocklist.clear();
  job.failuresByWorker.clear();
  return true;
}

const Lease& Scheduler::validLease(const std::string& leaseId, int64_t now) const {
  auto it = leases_.find(leaseId);
  if (it == leases_.end()) {
    auto ended = endedLeases_.find(leaseId);
    if (ended != endedLeases_.end())
      throw LeaseRefused(
          ended->second == "job ended" ? LeaseProblem::JobEnded : LeaseProblem::Expired,
          fmt::format("lease {} is no longer valid: {}", leaseId, ended->second));
    throw LeaseRefused(LeaseProblem::Unknown, fmt::format("lease {} is unknown", leaseId));
  }
  if (it->second.deadlineMs <= now)
    throw LeaseRefused(LeaseProblem::Expired, fmt::format("lease {} expired", leaseId));
  return it->second;
}

void Scheduler::releaseLease(const std::string& leaseId, const std::string& reason) {
  auto it = leases_.find(leaseId);
  if (it == leases_.end()) return;
  auto job = jobs_.find(it->second.jobId);
  if (job != jobs_.end()) job->second.running--;
  if (endedLeases_.size() >= kMaxEndedLeases) endedLeases_.clear();
  endedLeases_[leaseId] = reason;
  endAttempt(it->second, reason);
  const TaskId taskId = it->second.taskId;
  backupCandidates_.erase({it->second.grantedMs, leaseId});
  leases_.erase(it);
  auto [first, last] = leasesOfTask_.equal_range(taskId);
  for (auto held = first; held != last; ++held)
    if (held->second == leaseId) {
      leasesOfTask_.erase(held);
      break;
    }
  // The remaining lease of a backed-up task may be backed up again.
  if (leasesOfTask_.count(taskId) == 1) {
    const Lease& remaining = leases_.at(leasesOfTask_.find(taskId)->second);
    backupCandidates_.insert({remaining.grantedMs, remaining.id});
  }
  // A lease that ended before the periodic flush never reached the store.
  if (store_ && leasesNotStored_.erase(leaseId) == 0) store_->deleteLease(leaseId);
}

void Scheduler::storeLeases() {
  if (!store_ || leasesNotStored_.empty()) return;
  StoreBatch batch(store_);
  for (const std::string& leaseId : leasesNotStored_) {
    const Lease& lease = leases_.at(leaseId);
    store_->updateTask(tasks_.at(lease.taskId));
    store_->insertLease(lease);
  }
  leasesNotStored_.clear();
}

void Scheduler::forgiveStall(int64_t now) {
  if (options_.stallThresholdMs <= 0 || lastTickMs_ < 0) return;
  if (now - lastTickMs_ <= options_.stallThresholdMs) return;
  // Workers could not reach a stalled master; give them a full period, as after a restart.
  const int64_t deadline = now + options_.leaseDurationMs;
  for (auto& [id, lease] : leases_) {
    if (lease.deadlineMs >= deadline) continue;
    lease.deadlineMs = deadline;
    expiryQueue_.push({deadline, id});
  }
  lastTickMs_ = now;
}

void Scheduler::expireLocked(int64_t now) {
  forgiveStall(now);
  StoreBatch batch(expiryQueue_.empty() || expiryQueue_.top().first > now ? nullptr : store_);
  while (!expiryQueue_.empty() && expiryQueue_.top().first <= now) {
    const auto [deadline, leaseId] = expiryQueue_.top();
    expiryQueue_.pop();
    auto it = leases_.find(leaseId);
    // Heartbeats push a new entry instead of editing the queue; skip the outdated ones.
    if (it == leases_.end() || it->second.deadlineMs != deadline) continue;
    const Lease lease = it->second;
    releaseLease(leaseId, "expired");
    ++counters_.leaseExpiries;
    if (otherLeaseHolds(lease.taskId)) continue;  // its backup carries on
    if (chargedExpiries_.size() >= kMaxEndedLeases) chargedExpiries_.clear();
    chargedExpiries_[leaseId] = {lease.taskId, lease.workerId};
    failLocked(tasks_.at(lease.taskId), lease.workerId,
               fmt::format("lease {} of worker {} expired", leaseId, lease.workerId), false);
  }
}

bool Scheduler::forgiveExpiryLocked(const std::string& leaseId, const std::string& workerId) {
  auto charged = chargedExpiries_.find(leaseId);
  if (charged == chargedExpiries_.end() || charged->second.workerId != workerId) return false;
  const TaskId taskId = charged->second.taskId;
  chargedExpiries_.erase(charged);
  auto task = tasks_.find(taskId);
  if (task == tasks_.end() || task->second.attempts == 0) return false;
  JobEntry& job = entry(task->second.jobId);
  if (isFinal(job.record.state)) return false;  // too late: `tessera retry` gives attempts back
  task->second.attempts--;
  auto failures = job.failuresByWorker.find(workerId);
  if (failures != job.failuresByWorker.end() &&
      --failures->second < options_.blocklistAfterFailures)
    job.blocklist.erase(workerId);
  // Queued with the next commit: losing this to a crash only leaves the attempt charged.
  StoreBatch batch(store_);
  if (store_) store_->updateTask(task->second);
  return true;
}

bool Scheduler::forgiveExpiry(const std::string& leaseId, const std::string& workerId) {
  std::lock_guard lock(mutex_);
  return forgiveExpiryLocked(leaseId, workerId);
}

void Scheduler::expireLeases() {
  {
    std::lock_guard lock(mutex_);
    const int64_t now = clock_.nowMs();
    expireLocked(now);
    lastTickMs_ = now;
    storeLeases();
  }
  if (!store_) return;
  // Commits the leases still held, which no answer waits for, outside the lock so that
  // operations can join the commit. A failure is retried on the next call; the answers that needed
  // the pending batches reported it.
  try {
    store_->sync();
  } catch (const StoreError& error) {
    spdlog::error("{}; retrying", error.what());
  }
}

HeartbeatResult Scheduler::heartbeat(const std::string& workerId,
                                     const std::vector<std::string>& leaseIds) {
  std::lock_guard lock(mutex_);
  const int64_t now = clock_.nowMs();
  expireLocked(now);
  HeartbeatResult result;
  result.deadlineMs = now + options_.leaseDurationMs;
  for (const auto& leaseId : leaseIds) {
    auto it = leases_.find(leaseId);
    if (it == leases_.end() || it->second.workerId != workerId) {
      forgiveExpiryLocked(leaseId, workerId);
      result.stopLeaseIds.push_back(leaseId);
      continue;
    }
    it->second.deadlineMs = result.deadlineMs;
    expiryQueue_.push({result.deadlineMs, leaseId});
  }
  return result;
}

Lease Scheduler::leaseInfo(const std::string& leaseId) {
  std::lock_guard lock(mutex_);
  const int64_t now = clock_.nowMs();
  expireLocked(now);
  return validLease(leaseId, now);
}

std::vector<Lease> Scheduler::leasesOf(const std::string& workerId) const {
  std::lock_guard lock(mutex_);
  const int64_t now = clock_.nowMs();
  std::vector<Lease> held;
  for (const auto& [id, lease] : leases_)
    if (lease.workerId == workerId && lease.deadlineMs > now) held.push_back(lease);
  return held;
}

Task Scheduler::checkLease(const std::string& leaseId) {
  std::lock_guard lock(mutex_);
  const int64_t now = clock_.nowMs();
  expireLocked(now);
  return tasks_.at(validLease(leaseId, now).taskId);
}

void Scheduler::markDone(Task& task, JobEntry& job) {
  task.state = TaskState::Done;
  if (store_) store_->updateTask(task);
  if (task.kind == TaskKind::Tile) {
    job.tilesDone++;
    counters_.tilesAccepted++;
    if (task.sampleStart > 0) job.samplePassesDone++;
  }
  auto dependents = dependents_.find(task.id);
  if (dependents == dependents_.end()) return;
  for (TaskId dependentId : dependents->second) {
    if (--pendingDependencies_[dependentId] > 0) continue;
    Task& dependent = tasks_.at(dependentId);
    if (dependent.state != TaskState::Waiting) continue;
    makeReady(dependent, job);
  }
}

void Scheduler::makeReady(Task& task, JobEntry& job) {
  task.state = TaskState::Ready;
  if (store_) store_->updateTask(task);
  if (task.kind == TaskKind::Assembly)
    assemblyReady_.push_back(task.id);
  else
    job.ready.push_back(task.id);
}

void Scheduler::complete(const std::string& leaseId, const std::function<void()>& commitResult,
                         std::optional<double> relativeError) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  const int64_t now = clock_.nowMs();
  expireLocked(now);
  const Lease lease = validLease(leaseId, now);
  if (commitResult) commitResult();
  StoreBatch batch(store_);
  releaseLease(leaseId, "already completed");
  // The other copy of a backed-up task stops; its result will be refused.
  while (otherLeaseHolds(lease.taskId))
    releaseLease(leasesOfTask_.find(lease.taskId)->second, "another worker's result was accepted");
  JobEntry& job = entry(lease.jobId);
  const double took = static_cast<double>(now - lease.grantedMs);
  job.meanTaskMs = job.meanTaskMs == 0 ? took : 0.95 * job.meanTaskMs + 0.05 * took;
  Task& task = tasks_.at(lease.taskId);
  if (relativeError && job.record.spec.has_adaptive() && task.kind == TaskKind::Tile) {
    task.relativeError = *relativeError;
    addSamplePassIfNeeded(task, job);  // before markDone, so the assembly keeps waiting
  }
  markDone(task, job);
  notifyChange();
}

// Decided only by the tile's last pass (a requeued earlier pass renders the same samples, so
// its estimate, and so the decision, would be the same again) and only from the estimates its
// workers uploaded, so the graph does not depend on the workers or the arrival order.
void Scheduler::addSamplePassIfNeeded(const Task& finished, JobEntry& job) {
  std::vector<TaskId> assemblies;
  if (auto it = dependents_.find(finished.id); it != dependents_.end()) assemblies = it->second;
  if (assemblies.empty()) return;
  const Task& assembly = tasks_.at(assemblies.front());
  std::vector<PassStatistics> passes;
  for (TaskId id : assembly.dependencies) {
    const Task& pass = tasks_.at(id);
    if (pass.kind != TaskKind::Tile || pass.x0 != finished.x0 || pass.y0 != finished.y0) continue;
    if (pass.sampleEnd > finished.sampleEnd) return;  // a later pass exists already
    if (pass.relativeError < 0) return;               // an earlier pass not rendered yet
    passes.push_back({pass.sampleStart, pass.sampleEnd, pass.relativeError});
  }
  const v1::AdaptiveSampling& adaptive = job.record.spec.adaptive();
  std::optional<SamplePass> next;
  try {
    next = nextSamplePass(passes, {adaptive.target_error(), adaptive.max_samples_per_pixel()});
  } catch (const std::invalid_argument& error) {
    // The passes are the scheduler's own; a broken chain is a bug, not a reason to fail a job.
    spdlog::error("job {} task {}: no further sample pass: {}", job.record.id, finished.id,
                  error.what());
    return;
  }
  if (!next) return;
  Task pass;
  pass.id = nextTaskId_++;
  pass.jobId = finished.jobId;
  pass.kind = TaskKind::Tile;
  pass.frame = finished.frame;
  pass.x0 = finished.x0;
  pass.y0 = finished.y0;
  pass.x1 = finished.x1;
  pass.y1 = finished.y1;
  pass.sampleStart = next->sampleStart;
  pass.sampleEnd = next->sampleEnd;
  pass.state = TaskState::Ready;
  if (store_) store_->insertTasks({pass});
  indexTask(pass);
  for (TaskId id : assemblies) {
    Task& waiting = tasks_.at(id);
    waiting.dependencies.push_back(pass.id);
    dependents_[pass.id].push_back(id);
    pendingDependencies_[id]++;
    if (store_) store_->updateTask(waiting);
  }
  job.tilesTotal++;
  job.samplePasses++;
  job.ready.push_front(pass.id);  // its frame waits for it
}

bool Scheduler::failLocked(Task& task, const std::string& workerId, const std::string& error,
                           bool withBackoff) {
  JobEntry& job = entry(task.jobId);
  task.attempts++;
  ++counters_.failedAttempts;
  task.lastError = error;
  noteAttemptError(task, workerId, error);
  if (!workerId.empty() && ++job.failuresByWorker[workerId] >= options_.blocklistAfterFailures)
    job.blocklist.insert(workerId);
  if (isFinal(job.record.state)) return false;
  const int maxAttempts = task.kind == TaskKind::Assembly
                              ? std::max(job.record.maxAttempts, options_.maxAssemblyAttempts)
                              : job.record.maxAttempts;
  if (task.attempts >= maxAttempts) {
    task.state = TaskState::Failed;
    ++counters_.tasksFailed;
    if (store_) store_->updateTask(task);
    endJob(job, v1::JOB_FAILED,
           fmt::format("{} task {} (frame {}) failed {} times; last error: {}", toString(task.kind),
                       task.id, task.frame, task.attempts, error));
    return false;
  }
  task.state = TaskState::Ready;
  ++counters_.retries;
  // A lost lease says nothing against the task, so it goes back at once; a failure backs off.
  const int64_t backoff = withBackoff
                              ? std::min(options_.backoffMaxMs,
                                         options_.backoffBaseMs << std::min(task.attempts - 1, 20))
                              : 0;
  task.notBeforeMs = clock_.nowMs() + backoff;
  if (store_) store_->updateTask(task);
  if (task.kind == TaskKind::Assembly)
    assemblyReady_.push_back(task.id);
  else
    job.delayed.emplace(task.notBeforeMs, task.id);
  notifyChange();
  return true;
}

bool Scheduler::fail(const std::string& leaseId, const std::string& error) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  const int64_t now = clock_.nowMs();
  expireLocked(now);
  const Lease lease = validLease(leaseId, now);
  StoreBatch batch(store_);
  releaseLease(leaseId, "failed");
  if (otherLeaseHolds(lease.taskId)) return true;  // its backup carries on
  return failLocked(tasks_.at(lease.taskId), lease.workerId, error, true);
}

void Scheduler::endJob(JobEntry& job, v1::JobState state, const std::string& error) {
  job.record.state = state;
  job.record.error = error;
  job.ready.clear();
  job.delayed.clear();
  std::vector<std::string> held;
  for (const auto& [id, lease] : leases_)
    if (lease.jobId == job.record.id) held.push_back(id);
  for (const auto& id : held) releaseLease(id, "job ended");
  std::erase_if(assemblyReady_, [&](TaskId id) { return tasks_.at(id).jobId == job.record.id; });
  if (store_) store_->updateJobState(job.record.id, state, error);
  notifyChange();
}

void Scheduler::cancel(const std::string& jobId) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  JobEntry& job = entry(jobId);
  if (isFinal(job.record.state)) return;
  StoreBatch batch(store_);
  endJob(job, v1::JOB_CANCELLED, "cancelled by a client");
}

std::optional<Task> Scheduler::takeAssembly() {
  std::lock_guard lock(mutex_);
  const int64_t now = clock_.nowMs();
  // A failed assembly waits out its backoff; other frames may go first meanwhile.
  auto next = std::find_if(assemblyReady_.begin(), assemblyReady_.end(),
                           [&](TaskId id) { return tasks_.at(id).notBeforeMs <= now; });
  if (next == assemblyReady_.end()) return std::nullopt;
  Task& task = tasks_.at(*next);
  assemblyReady_.erase(next);
  task.state = TaskState::Leased;
  if (store_) store_->updateTask(task);
  return task;
}

void Scheduler::finishAssembly(TaskId assemblyTaskId, const std::string& output) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  Task& task = tasks_.at(assemblyTaskId);
  JobEntry& job = entry(task.jobId);
  if (task.state != TaskState::Leased || settleAssemblyOfEndedJob(task, job)) return;
  StoreBatch batch(store_);
  markDone(task, job);
  job.framesDone++;
  job.outputs.push_back(output);
  if (--job.assembliesLeft == 0) endJob(job, v1::JOB_DONE, "");
  notifyChange();
}

void Scheduler::failAssembly(TaskId assemblyTaskId, const std::string& error) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  Task& task = tasks_.at(assemblyTaskId);
  if (task.state != TaskState::Leased || settleAssemblyOfEndedJob(task, entry(task.jobId))) return;
  StoreBatch batch(store_);
  failLocked(task, "", error, true);
}

bool Scheduler::settleAssemblyOfEndedJob(Task& assembly, JobEntry& job) {
  if (!isFinal(job.record.state)) return false;
  // The job ended while its frame was written: the assembly is no longer running (a retry
  // assembles the frame again), so the job can be forgotten once retention says so.
  StoreBatch batch(store_);
  assembly.state = TaskState::Ready;
  if (store_) store_->updateTask(assembly);
  return true;
}

void Scheduler::redoTiles(TaskId assemblyTaskId, const std::vector<TaskId>& tileIds,
                          const std::string& reason) {
  std::lock_guard lock(mutex_);
  Task& assembly = tasks_.at(assemblyTaskId);
  JobEntry& job = entry(assembly.jobId);
  if (assembly.state != TaskState::Leased || settleAssemblyOfEndedJob(assembly, job)) return;
  StoreBatch batch(store_);
  int redone = 0;
  for (TaskId id : tileIds) {
    Task& tile = tasks_.at(id);
    if (tile.state != TaskState::Done || tile.jobId != assembly.jobId) continue;
    tile.state = TaskState::Ready;
    tile.notBeforeMs = 0;
    tile.lastError = reason;
    if (store_) store_->updateTask(tile);
    job.tilesDone--;
    job.ready.push_front(id);  // the frame waits for it: render it first
    ++redone;
  }
  pendingDependencies_[assemblyTaskId] += redone;
  assembly.state = redone > 0 ? TaskState::Waiting : TaskState::Ready;
  if (store_) store_->updateTask(assembly);
  if (redone == 0) assemblyReady_.push_back(assemblyTaskId);
  notifyChange();
}

v1::JobStatus Scheduler::retry(const std::string& jobId) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  JobEntry& job = entry(jobId);
  if (job.record.state != v1::JOB_FAILED && job.record.state != v1::JOB_CANCELLED)
    throw JobNotRetryable(fmt::format("job {} is {}: only a failed or cancelled job is retried",
                                      jobId, v1::JobState_Name(job.record.state)));
  StoreBatch batch(store_);
  job.failuresByWorker.clear();
  job.blocklist.clear();
  // Tasks in graph (id) order, so that the ready queue keeps its order.
  std::vector<TaskId> ids;
  for (const auto& [id, task] : tasks_)
    if (task.jobId == jobId && task.state != TaskState::Done) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  for (TaskId id : ids) {
    Task& task = tasks_.at(id);
    task.attempts = 0;
    task.notBeforeMs = 0;
    // A radiosity gate is done by the master when its solve ends, never leased.
    if (pendingDependencies_[id] > 0 || (isRadiosityTask(task) && radiosityInfo(task).gate())) {
      task.state = TaskState::Waiting;
      if (store_) store_->updateTask(task);
    } else {
      makeReady(task, job);
    }
  }
  job.record.state = job.tilesDone > 0 || job.framesDone > 0 ? v1::JOB_RUNNING : v1::JOB_QUEUED;
  job.record.error.clear();
  if (store_) store_->updateJobState(jobId, job.record.state, "");
  notifyChange();
  return statusLocked(job);
}

std::vector<std::string> Scheduler::forgetEndedJobs(size_t keep) {
  SyncOnReturn durable(store_);
  std::lock_guard lock(mutex_);
  size_t ended = 0;
  for (const auto& id : jobOrder_)
    if (isFinal(jobs_.at(id).record.state)) ++ended;
  if (ended <= keep) return {};
  std::set<std::string> doomed;
  for (size_t i = 0; i + 1 < jobOrder_.size() && doomed.size() < ended - keep; ++i)
    if (isFinal(jobs_.at(jobOrder_[i]).record.state)) doomed.insert(jobOrder_[i]);
  // One pass over the tasks: jobs still being assembled wait; the others' tasks go, and a
  // job's tasks are numbered contiguously, so the store deletes them by id range.
  std::map<std::string, std::pair<TaskId, TaskId>> taskRange;
  for (const auto& [id, task] : tasks_) {
    if (!doomed.count(task.jobId)) continue;
    if (task.state == TaskState::Leased) {
      doomed.erase(task.jobId);
      taskRange.erase(task.jobId);
      continue;
    }
    auto [range, added] = taskRange.try_emplace(task.jobId, id, id);
    range->second.first = std::min(range->second.first, id);
    range->second.second = std::max(range->second.second, id);
  }
  if (doomed.empty()) return {};
  StoreBatch batch(store_);
  for (auto it = tasks_.begin(); it != tasks_.end();) {
    if (doomed.count(it->second.jobId)) {
      dependents_.erase(it->first);
      pendingDependencies_.erase(it->first);
      attempts_.erase(it->first);
      it = tasks_.erase(it);
    } else {
      ++it;
    }
  }
  std::erase_if(jobOrder_, [&](const std::string& id) { return doomed.count(id) > 0; });
  for (const auto& id : doomed) {
    jobs_.erase(id);
    const auto range = taskRange.find(id);
    if (store_)
      store_->deleteJob(id, range == taskRange.end() ? 0 : range->second.first,
                        range == taskRange.end() ? 0 : range->second.second);
  }
  notifyChange();
  return {doomed.begin(), doomed.end()};
}

std::vector<Task> Scheduler::addTasks(const std::string& jobId, std::vector<Task> tasks) {
  std::lock_guard lock(mutex_);
  JobEntry& job = entry(jobId);
  if (isFinal(job.record.state)) return {};
  StoreBatch batch(store_);
  for (Task& task : tasks) {
    task.id = nextTaskId_++;
    task.jobId = jobId;
  }
  if (store_) store_->insertTasks(tasks);
  for (const Task& task : tasks) {
    indexTask(task);
    if (task.state == TaskState::Ready) job.ready.push_back(task.id);
  }
  notifyChange();
  return tasks;
}

void Scheduler::finishMasterTask(TaskId id) {
  std::lock_guard lock(mutex_);
  Task& task = tasks_.at(id);
  JobEntry& job = entry(task.jobId);
  if (task.state == TaskState::Done || isFinal(job.record.state)) return;
  StoreBatch batch(store_);
  markDone(task, job);
  notifyChange();
}

void Scheduler::failJob(const std::string& jobId, const std::string& error) {
  std::lock_guard lock(mutex_);
  JobEntry& job = entry(jobId);
  if (isFinal(job.record.state)) return;
  StoreBatch batch(store_);
  endJob(job, v1::JOB_FAILED, error);
}

std::vector<Task> Scheduler::tasksOfKind(const std::string& jobId, TaskKind kind) const {
  std::lock_guard lock(mutex_);
  entry(jobId);
  std::vector<Task> found;
  for (const auto& [id, task] : tasks_)
    if (task.jobId == jobId && task.kind == kind) found.push_back(task);
  std::sort(found.begin(), found.end(), [](const Task& a, const Task& b) { return a.id < b.id; });
  return found;
}

int Scheduler::activeWorkers() const {
  std::lock_guard lock(mutex_);
  const int64_t since = clock_.nowMs() - options_.leaseDurationMs;
  int count = 0;
  for (const auto& [worker, seen] : lastSeen_) count += seen >= since;
  return count;
}

JobRecord Scheduler::job(const std::string& jobId) const {
  std::lock_guard lock(mutex_);
  return entry(jobId).record;
}

v1::JobStatus Scheduler::statusLocked(const JobEntry& job) const {
  v1::JobStatus status;
  status.set_job_id(job.record.id);
  status.set_name(job.record.spec.name());
  status.set_state(job.record.state);
  status.set_priority(job.record.priority);
  status.set_frame_start(job.record.frameStart);
  status.set_frame_end(job.record.frameEnd);
  status.set_frame_count(static_cast<uint32_t>(job.record.frameCount()));
  status.set_tiles_total(job.tilesTotal);
  status.set_sample_passes(job.samplePasses);
  status.set_sample_passes_done(job.samplePassesDone);
  status.set_tiles_done(job.tilesDone);
  status.set_frames_done(job.framesDone);
  status.set_tasks_running(static_cast<uint32_t>(std::max(job.running, 0)));
  status.set_error(job.record.error);
  status.set_submitted_unix_ms(job.record.submittedMs);
  for (const auto& output : job.outputs) status.add_outputs(output);
  // ETA from the tile rate since this master first leased a tile of the job.
  double eta = -1.0;
  const uint64_t doneHere = job.tilesDone - job.tilesDoneAtFirstLease;
  if (isFinal(job.record.state)) {
    eta = 0.0;
  } else if (job.firstLeaseMs >= 0 && doneHere > 0) {
    const double elapsedSeconds = (clock_.nowMs() - job.firstLeaseMs) / 1000.0;
    eta = elapsedSeconds / doneHere * static_cast<double>(job.tilesTotal - job.tilesDone);
  }
  status.set_eta_seconds(eta);
  return status;
}

v1::JobStatus Scheduler::status(const std::string& jobId) const {
  std::lock_guard lock(mutex_);
  return statusLocked(entry(jobId));
}

std::vector<v1::JobStatus> Scheduler::list(bool includeFinished) const {
  std::lock_guard lock(mutex_);
  std::vector<v1::JobStatus> all;
  for (const auto& id : jobOrder_) {
    const JobEntry& job = jobs_.at(id);
    if (includeFinished || !isFinal(job.record.state)) all.push_back(statusLocked(job));
  }
  return all;
}

Scheduler::JobPage Scheduler::listPage(bool includeFinished, int64_t afterSeq, size_t limit) const {
  std::lock_guard lock(mutex_);
  JobPage page;
  for (const auto& id : jobOrder_) {
    const JobEntry& job = jobs_.at(id);
    if (job.record.seq <= afterSeq || (!includeFinished && isFinal(job.record.state))) continue;
    if (page.jobs.size() >= limit) {
      page.more = true;
      break;
    }
    page.jobs.push_back(statusLocked(job));
    page.lastSeq = job.record.seq;
  }
  return page;
}

std::vector<Task> Scheduler::tilesOfFrame(const std::string& jobId, int frame) const {
  std::lock_guard lock(mutex_);
  entry(jobId);
  std::vector<Task> tiles;
  for (const auto& [id, task] : tasks_)
    if (task.jobId == jobId && task.frame == frame && task.kind == TaskKind::Tile)
      tiles.push_back(task);
  std::sort(tiles.begin(), tiles.end(), [](const Task& a, const Task& b) { return a.id < b.id; });
  return tiles;
}

Task Scheduler::task(TaskId id) const {
  std::lock_guard lock(mutex_);
  return tasks_.at(id);
}

void Scheduler::waitForWork(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  const uint64_t seen = changeCount_;
  changed_.wait_for(lock, timeout, [&] { return changeCount_ != seen || waitsInterrupted_; });
}

uint64_t Scheduler::changeCount() const {
  std::lock_guard lock(mutex_);
  return changeCount_;
}

void Scheduler::waitForChange(uint64_t seen, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return changeCount_ != seen || waitsInterrupted_; });
}

void Scheduler::interruptWaits() {
  std::lock_guard lock(mutex_);
  waitsInterrupted_ = true;
  changed_.notify_all();
}

bool Scheduler::waitsInterrupted() const {
  std::lock_guard lock(mutex_);
  return waitsInterrupted_;
}

uint64_t Scheduler::tilesAccepted() const {
  std::lock_guard lock(mutex_);
  return counters_.tilesAccepted;
}

}  // namespace tessera::scheduler
