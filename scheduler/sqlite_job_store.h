#pragma once
// JobStore on SQLite in WAL mode with group commit: writes are queued in memory by batch, and
// sync() applies every ended batch in one transaction. Concurrent syncs queue behind the one
// committing and find their batches committed by it, so N concurrent results cost one commit.
// A leader whose last commit answered several callers first waits, at most gatherLimit, for as
// many batches to end again: they are usually those callers' next results, on their way.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "scheduler/job_store.h"

struct sqlite3;
struct sqlite3_stmt;

namespace tessera::scheduler {

class SqliteJobStore final : public JobStore {
 public:
  struct Options {
    // The longest a leading sync waits for the next group. Short against a worker's round trip;
    // spent only while the load that filled the last commit lasts or just after it stopped.
    // Zero: a sync commits what has ended when it leads (for comparison in benchmarks).
    std::chrono::microseconds gatherLimit{500};
    // Hold the database's file lock from opening to closing (SQLite's exclusive locking mode).
    // False: lock per transaction, so another process may read the store meanwhile.
    bool exclusiveLock = true;
  };
  // Opens or creates the database; ":memory:" for a throwaway store. Throws StoreError.
  explicit SqliteJobStore(const std::filesystem::path& path) : SqliteJobStore(path, Options{}) {}
  SqliteJobStore(const std::filesystem::path& path, Options options);
  ~SqliteJobStore() override;

  void beginBatch() override;
  void commitBatch() override;
  void sync() override;
  void insertJob(const JobRecord& job, const std::vector<Task>& tasks) override;
  void updateJobState(const std::string& jobId, v1::JobState state,
                      const std::string& error) override;
  void updateJobPriority(const std::string& jobId, uint32_t priority) override;
  void updateTask(const Task& task) override;
  void insertTasks(const std::vector<Task>& tasks) override;
  void insertLease(const Lease& lease) override;
  void deleteLease(const std::string& leaseId) override;
  void deleteJob(const std::string& jobId, TaskId firstTask, TaskId lastTask) override;
  StoredState load() override;

  uint64_t commits() const { return commits_; }          // transactions committed
  uint64_t rows() const { return rows_; }                // rows written by them
  uint64_t gatherWaits() const { return gatherWaits_; }  // leaders that waited for a group

 private:
  using Write = std::function<void()>;
  void record(Write write);
  void endBatchLocked();
  void lead(std::unique_lock<std::mutex>& lock);
  void apply(std::vector<Write>& writes, bool fsync);
  void writeTask(const Task& task);  // inside a recorded write
  void exec(const char* sql);
  void addColumnIfMissing(const char* table, const char* column, const char* type);
  sqlite3_stmt* prepare(const char* sql);
  void step(sqlite3_stmt* statement, const char* what);

  std::string path_;
  Options options_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insertJob_ = nullptr;
  sqlite3_stmt* updateJob_ = nullptr;
  sqlite3_stmt* updateJobPriority_ = nullptr;
  sqlite3_stmt* insertTask_ = nullptr;
  sqlite3_stmt* updateTask_ = nullptr;
  sqlite3_stmt* insertLease_ = nullptr;
  sqlite3_stmt* deleteLease_ = nullptr;
  sqlite3_stmt* deleteJob_ = nullptr;
  sqlite3_stmt* deleteTasks_ = nullptr;
  sqlite3_stmt* deleteJobLeases_ = nullptr;
  sqlite3_stmt* begin_ = nullptr;
  sqlite3_stmt* commit_ = nullptr;

  std::mutex pendingMutex_;  // guards the queue and the commit bookkeeping below
  std::vector<Write> pending_;
  size_t endedWrites_ = 0;  // pending_[0, endedWrites_) belong to ended batches
  uint64_t endedBatches_ = 0;
  int pendingJobInserts_ = 0;  // pending batches that insert a job: their commit is fsynced
  int batchDepth_ = 0;

  uint64_t durableBatches_ = 0;
  bool committing_ = false;  // a leader is committing; the other syncs wait for durableChanged_
  bool leaderGathering_ = false;
  uint64_t lastGroupBatches_ = 0;  // batches the last commit made durable
  std::condition_variable durableChanged_, batchEnded_;

  std::mutex commitMutex_;  // guards db_ and the statements
  std::atomic<uint64_t> commits_{0}, rows_{0}, gatherWaits_{0};
};

}  // namespace tessera::scheduler
