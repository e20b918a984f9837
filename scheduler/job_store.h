#pragma once
// Where the scheduler persists jobs, tasks and leases. Every scheduler operation writes its
// changes inside one batch; an operation whose answer promises durability (a submit, an accepted
// result, ...) returns only after sync(), so an answer a client or worker has seen is on disk.
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "scheduler/job_record.h"
#include "scheduler/lease.h"
#include "scheduler/task.h"

namespace tessera::scheduler {

// The store could not make a batch durable (disk full, I/O error). The batch stays pending and
// is retried by the next sync; the answer that needed it must be an error.
struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StoredState {
  std::vector<JobRecord> jobs;  // in submission order
  std::vector<Task> tasks;
  std::vector<Lease> leases;
};

class JobStore {
 public:
  virtual ~JobStore() = default;
  // A batch groups the writes of one operation; it becomes durable whole or not at all. Ending a
  // batch does no I/O and cannot fail. Writes outside a batch are a batch of their own.
  virtual void beginBatch() = 0;
  virtual void commitBatch() = 0;
  // Makes every batch ended before the call durable. Concurrent callers share one commit (group
  // commit). Throws StoreError; the batches then stay pending for the next sync.
  virtual void sync() = 0;
  virtual void insertJob(const JobRecord& job, const std::vector<Task>& tasks) = 0;
  virtual void updateJobState(const std::string& jobId, v1::JobState state,
                              const std::string& error) = 0;
  virtual void updateJobPriority(const std::string& jobId, uint32_t priority) = 0;
  virtual void updateTask(const Task& task) = 0;
  // Tasks added to a stored job after submission (a radiosity solve's next round).
  virtual void insertTasks(const std::vector<Task>& tasks) = 0;
  virtual void insertLease(const Lease& lease) = 0;
  virtual void deleteLease(const std::string& leaseId) = 0;
  // Removes an ended job with its tasks (ids firstTask..lastTask) and any lease rows left.
  virtual void deleteJob(const std::string& jobId, TaskId firstTask, TaskId lastTask) = 0;
  virtual StoredState load() = 0;  // syncs first
};

// Groups the writes of one scheduler operation; ends the batch on scope exit (also on
// exceptions, since the in-memory state has changed as far as it got).
class StoreBatch {
 public:
  explicit StoreBatch(JobStore* store) : store_(store) {
    if (store_) store_->beginBatch();
  }
  ~StoreBatch() {
    if (store_) store_->commitBatch();
  }
  StoreBatch(const StoreBatch&) = delete;
  StoreBatch& operator=(const StoreBatch&) = delete;

 private:
  JobStore* store_;
};

// Declared before the scheduler's lock in an operation whose answer must be durable: on a normal
// return it syncs after the lock is released, so operations that finish meanwhile share the
// commit. Not run when the operation throws (it answered nothing).
class SyncOnReturn {
 public:
  explicit SyncOnReturn(JobStore* store) : store_(store), exceptions_(std::uncaught_exceptions()) {}
  ~SyncOnReturn() noexcept(false) {
    if (store_ && std::uncaught_exceptions() == exceptions_) store_->sync();
  }
  SyncOnReturn(const SyncOnReturn&) = delete;
  SyncOnReturn& operator=(const SyncOnReturn&) = delete;

 private:
  JobStore* store_;
  int exceptions_;
};

}  // namespace tessera::scheduler
