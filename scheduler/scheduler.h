#pragma once
// The master's brain, without any networking: jobs become task graphs, workers pull tasks under
// leases, results are accepted once, failures retried with backoff, several jobs share workers by
// priority. Thread-safe. Every operation writes its changes to the store; those whose answer is a
// promise (submit, complete, fail, cancel, assembly) return after the store synced them, outside
// the lock, so concurrent completions share one commit. They throw StoreError when the commit
// failed: the change stays in memory and pending in the store, retried by the next sync.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <queue>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "scheduler/clock.h"
#include "scheduler/job_record.h"
#include "scheduler/job_store.h"
#include "scheduler/lease.h"
#include "scheduler/scheduler_counters.h"
#include "scheduler/task.h"
#include "scheduler/task_attempt.h"

namespace tessera::scheduler {

struct SchedulerOptions {
  int64_t leaseDurationMs = 15000;  // a heartbeat extends a lease by this much
  int64_t backoffBaseMs = 500;      // first retry waits this long, then doubling...
  int64_t backoffMaxMs = 30000;     // ...up to this
  int blocklistAfterFailures = 3;   // failures of one worker on one job before it is kept off it
  // When no task is ready, an idle worker gets a backup lease on the task that has run longest
  // (once it has run this long and longer than the job's mean task): the first result wins. This
  // cuts the end-of-job tail left by slow or silently dead workers. 0 disables backups.
  int64_t backupMinAgeMs = 5000;
  // Assembly fails for the master's reasons (a full disk), not a worker's: it gets more tries,
  // with the same backoff, before the job fails (about three minutes with the defaults).
  int maxAssemblyAttempts = 12;
  // A gap this long between expireLeases() calls means the master itself stalled (stopped,
  // swapped out): leases then get a fresh period instead of being charged to their tasks.
  // 0 turns the check off (tests that drive time by hand).
  int64_t stallThresholdMs = 0;
};

// Why a result or heartbeat for a lease is refused.
enum class LeaseProblem { Unknown, Expired, JobEnded };

struct LeaseRefused : std::runtime_error {
  LeaseRefused(LeaseProblem problem, const std::string& message)
      : std::runtime_error(message), problem(problem) {}
  LeaseProblem problem;
};

struct JobNotFound : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Only a failed or cancelled job can be retried.
struct JobNotRetryable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A job-control request that names a field wrongly (a frame the job lacks, a tile beyond the
// frame, a priority out of range); the message names the field.
struct InvalidControl : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// A job-control request the job's state does not allow now (requeue of a failed job, of a frame
// being assembled).
struct ControlRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What Scheduler::requeue renders again: a whole frame, one tile of it, or one tile task.
struct RequeueTarget {
  std::optional<int> frame;
  std::optional<uint32_t> tile;  // index within the frame, row by row
  std::optional<TaskId> taskId;
};

// A task with its place in the frame and the attempts this master has seen.
struct TaskView {
  Task task;
  uint32_t tile = 0;  // index within the frame (tile tasks)
  std::vector<TaskAttempt> history;
};

// What one worker holds and has delivered, as the scheduler knows it.
struct WorkerActivity {
  std::vector<TaskView> leased;  // without history
  uint64_t tilesDone = 0;
};

struct LeaseGrant {
  Lease lease;
  Task task;
};

struct HeartbeatResult {
  std::vector<std::string> stopLeaseIds;  // no longer valid: the worker must stop these
  int64_t deadlineMs = 0;                 // new deadline of the others
};

class Scheduler {
 public:
  // `store` may be null (nothing persisted: benchmarks and some tests).
  Scheduler(const Clock& clock, JobStore* store, SchedulerOptions options = {});
  // Queues the leases not stored yet, so that a master stopping in order keeps its workers'
  // leases (the store, which outlives the scheduler, commits them when it closes).
  ~Scheduler();

  // Rebuilds every job from the store after a restart: finished tasks stay finished, tasks of
  // lost leases are ready again, and leases still held by live workers keep running.
  void restore();

  // Stores the job and its task graph; assigns and returns its id.
  std::string submit(JobRecord job);

  // Leases the next ready tile task for `workerId`, choosing the job by weighted fair share
  // (the smallest virtual time, see JobEntry::virtualTime). Expired leases are reclaimed first.
  // With nothing ready, it may grant a backup lease on a long-running task (see
  // SchedulerOptions::backupMinAgeMs).
  std::optional<LeaseGrant> lease(const std::string& workerId);

  // Extends `workerId`'s valid leases; the others are listed to stop. A lease that expired while
  // its worker was alive after all (cut off by the network, stopped) is forgiven: see
  // forgiveExpiry().
  HeartbeatResult heartbeat(const std::string& workerId, const std::vector<std::string>& leaseIds);

  // `workerId` shows that it was alive while its lease `leaseId` expired (it names the lease in
  // a heartbeat or sends its result): the attempt that expiry charged to the task, and the
  // failure counted against the worker, are given back, once. A worker that died (a crash, a
  // SIGKILL) never names its leases again, so a task that kills its workers still runs out of
  // attempts. Returns true when something was given back.
  bool forgiveExpiry(const std::string& leaseId, const std::string& workerId);

  // The task a lease covers, if the lease is valid now. Throws LeaseRefused.
  Task checkLease(const std::string& leaseId);
  // The lease itself (its worker and job), if valid now. Throws LeaseRefused.
  Lease leaseInfo(const std::string& leaseId);
  // The leases `workerId` holds that are valid now.
  std::vector<Lease> leasesOf(const std::string& workerId) const;

  // Accepts the result of a leased task. `commitResult` (publishing the stored result) runs
  // under the scheduler's lock after the lease is checked, so a result is published only under
  // a valid lease. Throws LeaseRefused when the lease is no longer valid (nothing published),
  // or whatever `commitResult` throws (the lease stays as it was).
  // `relativeError`: a sample pass's uploaded estimate (a job with adaptive sampling); when the
  // tile's passes are still above the job's target, the next pass (nextSamplePass) is added in
  // the same commit, and the frame's assembly waits for it.
  void complete(const std::string& leaseId, const std::function<void()>& commitResult = {},
                std::optional<double> relativeError = std::nullopt);

  // A leased task failed (worker error or a refused result). Returns true when it will be
  // retried, false when its attempts are exhausted and the job failed. Throws LeaseRefused.
  bool fail(const std::string& leaseId, const std::string& error);

  // Returns expired leases' tasks to the queue (each expiry counts as a failed attempt), stores
  // the leases granted since the last call that are still held, and commits pending writes
  // (logging a failure). The master calls it every 100 ms.
  void expireLeases();

  // Cancels a job: queued tasks are dropped, leased ones are told to stop. Throws JobNotFound.
  void cancel(const std::string& jobId);

  // Master-side assembly: the next frame whose tiles are all done.
  std::optional<Task> takeAssembly();
  void finishAssembly(TaskId assemblyTaskId, const std::string& output);
  void failAssembly(TaskId assemblyTaskId, const std::string& error);
  // Assembly found these finished tiles missing or damaged: they are rendered again (no
  // attempt charged) and the assembly waits for them.
  void redoTiles(TaskId assemblyTaskId, const std::vector<TaskId>& tileIds,
                 const std::string& reason);

  // Puts a failed or cancelled job back to work: unfinished tasks get their attempts back.
  // Throws JobNotFound or JobNotRetryable.
  v1::JobStatus retry(const std::string& jobId);

  // Retention: forgets the oldest ended (done, failed, cancelled) jobs beyond the newest `keep`
  // ended ones; their records and tasks leave memory and the store, and they are NOT_FOUND from
  // then on. The most recently submitted job is always kept, so that no job or task id is
  // handed out twice after a restart; a job with a frame being assembled waits for the next
  // call. Returns the ids forgotten.
  std::vector<std::string> forgetEndedJobs(size_t keep);
  // Radiosity solves (radiosity_task.h). These three do not sync: their writes become durable
  // with the next operation that does, and a master that restarts before that re-derives them
  // from its radiosity store. Adds tasks to a job that is still running and returns them with
  // their ids (nothing for an ended job); Ready ones are leasable at once.
  std::vector<Task> addTasks(const std::string& jobId, std::vector<Task> tasks);
  // Marks a task that is done on the master (a radiosity gate) done, readying its dependents.
  void finishMasterTask(TaskId id);
  // Ends a running job as failed with `error` (a master-side step of it failed for good).
  void failJob(const std::string& jobId, const std::string& error);
  // A job's tasks of one kind, by id. Throws JobNotFound.
  std::vector<Task> tasksOfKind(const std::string& jobId, TaskKind kind) const;
  // Workers that asked for work within the last lease period.
  int activeWorkers() const;

  // Job control (job_control.cpp). Each throws JobNotFound for an unknown job.
  // Pause: leased tasks finish and are kept; no task of the job is leased (nor backed up)
  // until resume. Stored, so a restarted master keeps it paused. Pausing an ended job changes
  // nothing.
  v1::JobStatus pause(const std::string& jobId);
  v1::JobStatus resume(const std::string& jobId);
  // Renders finished tiles again (first in the queue, attempts reset) and assembles their
  // frame again; tiles queued or running already are left alone. Returns how many went back.
  // Throws InvalidControl (no such frame, tile or task) or ControlRefused (a failed or
  // cancelled job, or the frame is being assembled right now).
  int requeue(const std::string& jobId, const RequeueTarget& target);
  // Throws InvalidControl unless 1 <= priority <= 100.
  v1::JobStatus setPriority(const std::string& jobId, uint32_t priority);
  // The job's tasks in graph order, optionally of one frame (InvalidControl when it has none).
  std::vector<TaskView> tasksOf(const std::string& jobId, std::optional<int> frame) const;
  // Per worker id: its valid leases and the tiles it delivered since this master started.
  std::map<std::string, WorkerActivity> workerActivity() const;

  JobRecord job(const std::string& jobId) const;         // throws JobNotFound
  v1::JobStatus status(const std::string& jobId) const;  // throws JobNotFound
  std::vector<v1::JobStatus> list(bool includeFinished) const;
  // At most `limit` jobs submitted after the one numbered `afterSeq`, in submission order.
  struct JobPage {
    std::vector<v1::JobStatus> jobs;
    int64_t lastSeq = 0;  // of the last job in `jobs`
    bool more = false;    // further jobs follow
  };
  JobPage listPage(bool includeFinished, int64_t afterSeq, size_t limit) const;
  // Finished tile tasks of a frame in graph (row-major) order: the fixed assembly order.
  std::vector<Task> tilesOfFrame(const std::string& jobId, int frame) const;
  Task task(TaskId id) const;

  // Real-time waits for the network layer: until a task may be ready, or anything changed.
  void waitForWork(std::chrono::milliseconds timeout);
  uint64_t changeCount() const;
  void waitForChange(uint64_t seen, std::chrono::milliseconds timeout);
  // Ends every wait above, now and from then on, so a stopping master's long polls and
  // housekeeping return at once instead of sleeping out their timeouts.
  void interruptWaits();
  bool waitsInterrupted() const;

  // Counters for tests and benchmarks.
  uint64_t tilesAccepted() const;
  // For /metrics (scheduler_counters.cpp).
  SchedulerCounters counters() const;
  TaskCounts taskCounts() const;

 private:
  struct JobEntry {
    JobRecord record;
    std::deque<TaskId> ready;                // leasable now, in graph order
    std::multimap<int64_t, TaskId> delayed;  // retries waiting for their backoff
    int running = 0;
    // Stride scheduling: every lease the fair share grants the job adds kFairShareStride /
    // priority, and the next lease goes to the contending job (ready work, not paused) with the
    // smallest value, so a job of priority p gets p shares of the leases with any number of
    // workers. A job that starts contending (submitted, resumed, given ready work again) starts
    // no lower than fairShareNow_, so it cannot bank credit for the time it had nothing to run.
    // In memory only: a restarted master starts every job at 0.
    uint64_t virtualTime = 0;
    bool contending = false;  // had ready work at the last lease()
    uint64_t tilesTotal = 0, tilesDone = 0;
    uint32_t framesDone = 0;
    int assembliesLeft = 0;
    std::vector<std::string> outputs;
    std::map<std::string, int> failuresByWorker;
    std::set<std::string> blocklist;
    int64_t firstLeaseMs = -1;
    uint64_t tilesDoneAtFirstLease = 0;
    double meanTaskMs = 0;                            // moving mean of lease-to-result times
    uint64_t samplePasses = 0, samplePassesDone = 0;  // adaptive passes after the first
    // Worker -> the part of the radiosity round it leased last (radiosity_task.h).
    std::map<std::string, int> radiosityPartOf;
  };

  JobEntry& entry(const std::string& jobId);
  const JobEntry& entry(const std::string& jobId) const;
  void indexTask(const Task& task);
  void makeReady(Task& task, JobEntry& job);
  void promoteDelayed(JobEntry& job, int64_t now);
  void expireLocked(int64_t now);
  void forgiveStall(int64_t now);
  bool liftBlocklistIfEveryWorkerIsOnIt(JobEntry& job, int64_t now);
  Lease grantLease(Task& task, JobEntry& job, const std::string& workerId, int64_t now);
  std::deque<TaskId>::iterator pickReady(JobEntry& job, const std::string& workerId, int64_t now);
  // The job whose task this worker gets, and that task's place in its ready queue.
  struct FairPick {
    JobEntry* job = nullptr;
    std::deque<TaskId>::iterator task;
  };
  FairPick pickFairShare(const std::string& workerId, int64_t now);
  std::optional<LeaseGrant> backupLease(const std::string& workerId, int64_t now);
  bool otherLeaseHolds(TaskId taskId) const;
  const Lease& validLease(const std::string& leaseId, int64_t now) const;
  void releaseLease(const std::string& leaseId, const std::string& reason);
  void storeLeases();
  bool failLocked(Task& task, const std::string& workerId, const std::string& error,
                  bool withBackoff);
  bool forgiveExpiryLocked(const std::string& leaseId, const std::string& workerId);
  void markDone(Task& task, JobEntry& job);
  void addSamplePassIfNeeded(const Task& finished, JobEntry& job);
  void endJob(JobEntry& job, v1::JobState state, const std::string& error);
  // True (and the assembly no longer counted as running) when its job has ended.
  bool settleAssemblyOfEndedJob(Task& assembly, JobEntry& job);
  v1::JobStatus statusLocked(const JobEntry& job) const;
  std::string newLeaseId(TaskId taskId);
  void notifyChange();
  // Job-control bookkeeping (job_control.cpp).
  uint32_t tileIndexLocked(const Task& task) const;
  std::vector<TaskId> requeueTilesLocked(const JobEntry& job, const RequeueTarget& target) const;
  void beginAttempt(const Lease& lease);
  void endAttempt(const Lease& lease, const std::string& reason);
  void noteAttemptError(const Task& task, const std::string& workerId, const std::string& error);

  const Clock& clock_;
  JobStore* store_;
  SchedulerOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  uint64_t changeCount_ = 0;
  bool waitsInterrupted_ = false;
  std::map<std::string, JobEntry> jobs_;
  std::vector<std::string> jobOrder_;  // submission order
  std::unordered_map<TaskId, Task> tasks_;
  std::unordered_map<TaskId, std::vector<TaskId>> dependents_;
  std::unordered_map<TaskId, int> pendingDependencies_;
  std::unordered_map<std::string, Lease> leases_;
  // Granted since the last expireLeases(), which stores those still held (with their task's
  // Leased state). A lease that ends sooner costs the store nothing; one lost to a master crash
  // only means its task is leased again after the restart (its result there is refused).
  std::unordered_set<std::string> leasesNotStored_;
  std::unordered_multimap<TaskId, std::string> leasesOfTask_;
  // Leases that are their task's only one, oldest first: the candidates for a backup.
  std::set<std::pair<int64_t, std::string>> backupCandidates_;
  std::unordered_map<std::string, int64_t> lastSeen_;         // worker id -> last lease call
  std::unordered_map<std::string, std::string> endedLeases_;  // lease id -> why, for messages
  struct ChargedExpiry {
    TaskId taskId;
    std::string workerId;
  };
  // Expired leases whose task was charged an attempt, until their worker shows it was alive.
  std::unordered_map<std::string, ChargedExpiry> chargedExpiries_;
  using Expiry = std::pair<int64_t, std::string>;
  std::priority_queue<Expiry, std::vector<Expiry>, std::greater<Expiry>> expiryQueue_;
  std::deque<TaskId> assemblyReady_;
  // The smallest virtual time among the contending jobs, never decreasing: where a job that
  // starts contending starts.
  uint64_t fairShareNow_ = 0;
  int64_t nextJobSeq_ = 1;
  TaskId nextTaskId_ = 1;
  SchedulerCounters counters_;
  int64_t lastTickMs_ = -1;  // last expireLeases() call, for stall detection
  std::unordered_map<TaskId, std::vector<TaskAttempt>> attempts_;  // recent, per task
  std::unordered_map<std::string, uint64_t> tilesByWorker_;
};

}  // namespace tessera::scheduler
