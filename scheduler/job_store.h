#pragma once
// Where the scheduler persists jobs, tasks and leases. Every scheduler operation writes its
// changes inside one batch before it returns, so an answer a client or worker has seen is on disk.
#include <string>
#include <vector>

#include "scheduler/job_record.h"
#include "scheduler/lease.h"
#include "scheduler/task.h"

namespace tessera::scheduler {

struct StoredState {
  std::vector<JobRecord> jobs;  // in submission order
  std::vector<Task> tasks;
  std::vector<Lease> leases;
};

class JobStore {
 public:
  virtual ~JobStore() = default;
  virtual void beginBatch() = 0;
  // `durable` false lets the store keep the transaction open for later batches (see
  // StoreBatch::Lazy); flush() commits whatever is pending.
  virtual void commitBatch(bool durable = true) = 0;
  virtual void flush() = 0;
  virtual void insertJob(const JobRecord& job, const std::vector<Task>& tasks) = 0;
  virtual void updateJobState(const std::string& jobId, v1::JobState state,
                              const std::string& error) = 0;
  virtual void updateTask(const Task& task) = 0;
  virtual void insertLease(const Lease& lease) = 0;
  virtual void deleteLease(const std::string& leaseId) = 0;
  virtual StoredState load() = 0;
};

// Groups the writes of one scheduler operation; commits on scope exit (also on exceptions, since
// the in-memory state has changed as far as it got).
//
// A Lazy batch (granting a lease) may ride along with the next durable commit or the next
// flush (at most ~100 ms later): losing it in a crash only means the task is leased again after
// the restart and the old lease's result is refused, so nothing accepted is ever lost. This
// halves the commits per task, which is what bounds the scheduler's capacity.
class StoreBatch {
 public:
  enum Durability { Durable, Lazy };
  explicit StoreBatch(JobStore* store, Durability durability = Durable)
      : store_(store), durable_(durability == Durable) {
    if (store_) store_->beginBatch();
  }
  ~StoreBatch() {
    if (store_) store_->commitBatch(durable_);
  }
  StoreBatch(const StoreBatch&) = delete;
  StoreBatch& operator=(const StoreBatch&) = delete;

 private:
  JobStore* store_;
  bool durable_;
};

}  // namespace tessera::scheduler
