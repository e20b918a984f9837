#pragma once
// JobStore on SQLite in WAL mode: readers never block the writer, and a killed master loses at
// most what it had not yet answered.
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "scheduler/job_store.h"

struct sqlite3;
struct sqlite3_stmt;

namespace tessera::scheduler {

struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class SqliteJobStore final : public JobStore {
 public:
  // Opens or creates the database; ":memory:" for a throwaway store. Throws StoreError.
  explicit SqliteJobStore(const std::filesystem::path& path);
  ~SqliteJobStore() override;

  void beginBatch() override;
  void commitBatch(bool durable = true) override;
  void flush() override;
  void insertJob(const JobRecord& job, const std::vector<Task>& tasks) override;
  void updateJobState(const std::string& jobId, v1::JobState state,
                      const std::string& error) override;
  void updateTask(const Task& task) override;
  void insertLease(const Lease& lease) override;
  void deleteLease(const std::string& leaseId) override;
  StoredState load() override;

 private:
  void exec(const char* sql);
  sqlite3_stmt* prepare(const char* sql);
  void step(sqlite3_stmt* statement, const char* what);

  sqlite3* db_ = nullptr;
  sqlite3_stmt* insertJob_ = nullptr;
  sqlite3_stmt* updateJob_ = nullptr;
  sqlite3_stmt* insertTask_ = nullptr;
  sqlite3_stmt* updateTask_ = nullptr;
  sqlite3_stmt* insertLease_ = nullptr;
  sqlite3_stmt* deleteLease_ = nullptr;
  int batchDepth_ = 0;
  bool transactionOpen_ = false;
  int lazyBatches_ = 0;  // lazy batches in the open transaction
};

}  // namespace tessera::scheduler
