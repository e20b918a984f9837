#include "scheduler/sqlite_job_store.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <iterator>
#include <sstream>

namespace tessera::scheduler {
namespace {

std::string joinIds(const std::vector<TaskId>& ids) {
  std::string text;
  for (TaskId id : ids) {
    if (!text.empty()) text += ',';
    text += std::to_string(id);
  }
  return text;
}

std::vector<TaskId> splitIds(const std::string& text) {
  std::vector<TaskId> ids;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ','))
    if (!item.empty()) ids.push_back(std::stoull(item));
  return ids;
}

std::string joinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + '\n';
  return text;
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream stream(text);
  std::string line;
  while (std::getline(stream, line)) lines.push_back(line);
  return lines;
}

std::string columnText(sqlite3_stmt* statement, int column) {
  const auto* text = sqlite3_column_blob(statement, column);
  const int size = sqlite3_column_bytes(statement, column);
  return text ? std::string(static_cast<const char*>(text), size) : std::string();
}

void bindText(sqlite3_stmt* statement, int index, const std::string& text) {
  sqlite3_bind_text(statement, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
}

}  // namespace

SqliteJobStore::SqliteJobStore(const std::filesystem::path& path, Options options)
    : path_(path.string()), options_(options) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError("cannot open job store " + path.string() + ": " + message);
  }
  sqlite3_busy_timeout(db_, 5000);
  // Exclusive: the store takes the file's lock once and keeps it, so a transaction makes no
  // lock calls and the WAL index lives in memory instead of a shared -shm file; per result that
  // saves several system calls, which cost the most on a virtual machine. A second process
  // (another master on the same data directory) cannot open the store meanwhile.
  if (options_.exclusiveLock) exec("PRAGMA locking_mode=EXCLUSIVE");
  try {
    exec("PRAGMA journal_mode=WAL");
  } catch (const StoreError& error) {
    sqlite3_close(db_);
    db_ = nullptr;
    if (std::string(error.what()).find("locked") == std::string::npos) throw;
    throw StoreError("cannot open job store " + path.string() +
                     ": it is locked by another process (is another master using this data "
                     "directory?)");
  }
  // NORMAL in WAL mode survives a killed master; only an OS crash or power loss can drop the last
  // commits. A commit that inserts a job is fsynced (see apply), so no job id that a client was
  // given can be handed out again.
  exec("PRAGMA synchronous=NORMAL");
  // The WAL is truncated back to this size after a checkpoint, so a burst (or a full disk that
  // kept commits pending) does not leave it large for good.
  exec("PRAGMA journal_size_limit=67108864");
  exec(
      "CREATE TABLE IF NOT EXISTS jobs (id TEXT PRIMARY KEY, seq INTEGER, spec BLOB,"
      " frame_start INTEGER, frame_end INTEGER, width INTEGER, height INTEGER,"
      " tile_size INTEGER, spp INTEGER, priority INTEGER, max_attempts INTEGER, channels TEXT,"
      " state INTEGER, error TEXT, submitted_ms INTEGER)");
  exec(
      "CREATE TABLE IF NOT EXISTS tasks (id INTEGER PRIMARY KEY, job_id TEXT, kind INTEGER,"
      " frame INTEGER, x0 INTEGER, y0 INTEGER, x1 INTEGER, y1 INTEGER, sample_start INTEGER,"
      " sample_end INTEGER, deps TEXT, state INTEGER, attempts INTEGER, not_before INTEGER,"
      " last_error TEXT, rel_error REAL DEFAULT -1)");
  addColumnIfMissing("tasks", "rel_error", "REAL DEFAULT -1");
  exec(
      "CREATE TABLE IF NOT EXISTS leases (id TEXT PRIMARY KEY, task_id INTEGER, job_id TEXT,"
      " worker_id TEXT, deadline_ms INTEGER)");
  insertJob_ = prepare("INSERT INTO jobs VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  updateJob_ = prepare("UPDATE jobs SET state=?, error=? WHERE id=?");
  updateJobPriority_ = prepare("UPDATE jobs SET priority=? WHERE id=?");
  insertTask_ = prepare("INSERT INTO tasks VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  // Dependencies too: adaptive sampling adds sample passes that a frame's assembly waits for.
  updateTask_ = prepare(
      "UPDATE tasks SET state=?, attempts=?, not_before=?, last_error=?, deps=?, rel_error=?"
      " WHERE id=?");
  insertLease_ = prepare("INSERT OR REPLACE INTO leases VALUES (?,?,?,?,?)");
  deleteLease_ = prepare("DELETE FROM leases WHERE id=?");
  deleteJob_ = prepare("DELETE FROM jobs WHERE id=?");
  // By id range (the primary key), not by job_id, which has no index.
  deleteTasks_ = prepare("DELETE FROM tasks WHERE id BETWEEN ? AND ? AND job_id=?");
  deleteJobLeases_ = prepare("DELETE FROM leases WHERE job_id=?");
  // Prepared once: parsing them anew for every commit cost more than a task's update.
  begin_ = prepare("BEGIN");
  commit_ = prepare("COMMIT");
}

SqliteJobStore::~SqliteJobStore() {
  try {
    sync();
  } catch (const StoreError&) {
    // Nothing to do in a destructor; what was not committed is re-done after a restart.
  }
  for (auto* statement :
       {insertJob_, updateJob_, updateJobPriority_, insertTask_, updateTask_, insertLease_,
        deleteLease_, deleteJob_, deleteTasks_, deleteJobLeases_, begin_, commit_})
    sqlite3_finalize(statement);
  sqlite3_close(db_);
}

// A store written by an older master lacks the columns added since; they get their defaults.
void SqliteJobStore::addColumnIfMissing(const char* table, const char* column, const char* type) {
  sqlite3_stmt* info = prepare(fmt::format("PRAGMA table_info({})", table).c_str());
  bool present = false;
  while (sqlite3_step(info) == SQLITE_ROW) present |= columnText(info, 1) == column;
  sqlite3_finalize(info);
  if (!present) exec(fmt::format("ALTER TABLE {} ADD COLUMN {} {}", table, column, type).c_str());
}

void SqliteJobStore::exec(const char* sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw StoreError(std::string("job store: ") + message + " in: " + sql);
  }
}

sqlite3_stmt* SqliteJobStore::prepare(const char* sql) {
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(db_, sql, -1, &statement, nullptr) != SQLITE_OK)
    throw StoreError(std::string("job store: ") + sqlite3_errmsg(db_) + " in: " + sql);
  return statement;
}

void SqliteJobStore::step(sqlite3_stmt* statement, const char* what) {
  const int result = sqlite3_step(statement);
  sqlite3_reset(statement);
  sqlite3_clear_bindings(statement);
  if (result != SQLITE_DONE)
    throw StoreError(std::string("job store: cannot ") + what + ": " + sqlite3_errmsg(db_));
}

void SqliteJobStore::beginBatch() {
  std::lock_guard lock(pendingMutex_);
  ++batchDepth_;
}

// Nested batches end with the outermost one.
void SqliteJobStore::commitBatch() {
  std::lock_guard lock(pendingMutex_);
  if (--batchDepth_ > 0) return;
  endBatchLocked();
}

void SqliteJobStore::record(Write write) {
  std::lock_guard lock(pendingMutex_);
  pending_.push_back(std::move(write));
  if (batchDepth_ > 0) return;
  endBatchLocked();
}

// A batch that wrote nothing is not counted: it has nothing to make durable, and counting it
// would make the next leader wait for a group that is not coming.
void SqliteJobStore::endBatchLocked() {
  if (pending_.size() == endedWrites_) return;
  endedWrites_ = pending_.size();
  ++endedBatches_;
  // Only the batch that completes the group wakes the gathering leader: waking it for each one
  // cost a context switch per result.
  if (leaderGathering_ && endedBatches_ - durableBatches_ >= lastGroupBatches_)
    batchEnded_.notify_one();
}

void SqliteJobStore::sync() {
  std::unique_lock lock(pendingMutex_);
  const uint64_t ticket = endedBatches_;
  while (durableBatches_ < ticket) {
    if (committing_) {  // a leader is committing: its commit or the next one holds this batch
      durableChanged_.wait(lock);
      continue;
    }
    lead(lock);  // commits every batch ended so far, this one included
    return;
  }
}

// Returns with `lock` released once the commit is done; throws StoreError with it held.
void SqliteJobStore::lead(std::unique_lock<std::mutex>& lock) {
  committing_ = true;
  // The followers the last commit answered are usually on their way back with their next
  // result; waking takes longer than a commit, so without this wait each commit would carry one.
  if (options_.gatherLimit.count() > 0 && lastGroupBatches_ > 1) {
    leaderGathering_ = true;
    ++gatherWaits_;
    batchEnded_.wait_for(lock, options_.gatherLimit,
                         [&] { return endedBatches_ - durableBatches_ >= lastGroupBatches_; });
    leaderGathering_ = false;
  }
  std::vector<Write> writes(std::make_move_iterator(pending_.begin()),
                            std::make_move_iterator(pending_.begin() + endedWrites_));
  pending_.erase(pending_.begin(), pending_.begin() + endedWrites_);
  endedWrites_ = 0;
  const uint64_t upTo = endedBatches_;
  const bool insertsJob = pendingJobInserts_ > 0;
  pendingJobInserts_ = 0;
  lock.unlock();
  try {
    std::lock_guard commit(commitMutex_);
    apply(writes, insertsJob);
  } catch (const StoreError& error) {
    // Nothing of the transaction reached the disk: keep its batches, in order, for the next sync.
    lock.lock();
    const size_t batches = upTo - durableBatches_;
    pending_.insert(pending_.begin(), std::make_move_iterator(writes.begin()),
                    std::make_move_iterator(writes.end()));
    endedWrites_ += writes.size();
    if (insertsJob) ++pendingJobInserts_;
    committing_ = false;
    lastGroupBatches_ = 0;
    durableChanged_.notify_all();
    throw StoreError(fmt::format("{} (is the disk of {} full?); {} changes kept to retry",
                                 error.what(), path_, batches));
  }
  writes.clear();  // the queued writes' captures are freed outside the lock
  lock.lock();
  lastGroupBatches_ = upTo - durableBatches_;
  durableBatches_ = upTo;
  committing_ = false;
  lock.unlock();
  // After unlocking, so that the woken followers do not at once block on the mutex still held.
  durableChanged_.notify_all();
}

void SqliteJobStore::apply(std::vector<Write>& writes, bool fsync) {
  if (writes.empty()) return;
  if (fsync) exec("PRAGMA synchronous=FULL");  // this commit syncs the WAL, and all before it
  step(begin_, "begin a transaction");
  try {
    for (auto& write : writes) write();
    step(commit_, "commit");
  } catch (const StoreError&) {
    if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    if (fsync) sqlite3_exec(db_, "PRAGMA synchronous=NORMAL", nullptr, nullptr, nullptr);
    throw;
  }
  if (fsync) exec("PRAGMA synchronous=NORMAL");
  commits_++;
  rows_ += writes.size();
}

void SqliteJobStore::insertJob(const JobRecord& job, const std::vector<Task>& tasks) {
  {
    std::lock_guard lock(pendingMutex_);
    ++pendingJobInserts_;
  }
  record([this, job, tasks] {
    const std::string spec = job.spec.SerializeAsString();
    bindText(insertJob_, 1, job.id);
    sqlite3_bind_int64(insertJob_, 2, job.seq);
    sqlite3_bind_blob(insertJob_, 3, spec.data(), static_cast<int>(spec.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int(insertJob_, 4, job.frameStart);
    sqlite3_bind_int(insertJob_, 5, job.frameEnd);
    sqlite3_bind_int(insertJob_, 6, job.width);
    sqlite3_bind_int(insertJob_, 7, job.height);
    sqlite3_bind_int(insertJob_, 8, job.tileSize);
    sqlite3_bind_int64(insertJob_, 9, job.samplesPerPixel);
    sqlite3_bind_int64(insertJob_, 10, job.priority);
    sqlite3_bind_int(insertJob_, 11, job.maxAttempts);
    bindText(insertJob_, 12, joinLines(job.channels));
    sqlite3_bind_int(insertJob_, 13, job.state);
    bindText(insertJob_, 14, job.error);
    sqlite3_bind_int64(insertJob_, 15, job.submittedMs);
    step(insertJob_, "insert job");
    for (const Task& task : tasks) writeTask(task);
  });
}

void SqliteJobStore::insertTasks(const std::vector<Task>& tasks) {
  record([this, tasks] {
    for (const Task& task : tasks) writeTask(task);
  });
}

void SqliteJobStore::writeTask(const Task& task) {
  sqlite3_bind_int64(insertTask_, 1, static_cast<sqlite3_int64>(task.id));
  bindText(insertTask_, 2, task.jobId);
  sqlite3_bind_int(insertTask_, 3, static_cast<int>(task.kind));
  sqlite3_bind_int(insertTask_, 4, task.frame);
  sqlite3_bind_int(insertTask_, 5, task.x0);
  sqlite3_bind_int(insertTask_, 6, task.y0);
  sqlite3_bind_int(insertTask_, 7, task.x1);
  sqlite3_bind_int(insertTask_, 8, task.y1);
  sqlite3_bind_int64(insertTask_, 9, task.sampleStart);
  sqlite3_bind_int64(insertTask_, 10, task.sampleEnd);
  bindText(insertTask_, 11, joinIds(task.dependencies));
  sqlite3_bind_int(insertTask_, 12, static_cast<int>(task.state));
  sqlite3_bind_int(insertTask_, 13, task.attempts);
  sqlite3_bind_int64(insertTask_, 14, task.notBeforeMs);
  bindText(insertTask_, 15, task.lastError);
  sqlite3_bind_double(insertTask_, 16, task.relativeError);
  step(insertTask_, "insert task");
}

void SqliteJobStore::updateJobState(const std::string& jobId, v1::JobState state,
                                    const std::string& error) {
  record([this, jobId, state, error] {
    sqlite3_bind_int(updateJob_, 1, state);
    bindText(updateJob_, 2, error);
    bindText(updateJob_, 3, jobId);
    step(updateJob_, "update job");
  });
}

void SqliteJobStore::updateJobPriority(const std::string& jobId, uint32_t priority) {
  record([this, jobId, priority] {
    sqlite3_bind_int64(updateJobPriority_, 1, priority);
    bindText(updateJobPriority_, 2, jobId);
    step(updateJobPriority_, "update job priority");
  });
}

void SqliteJobStore::deleteJob(const std::string& jobId, TaskId firstTask, TaskId lastTask) {
  record([this, jobId, firstTask, lastTask] {
    sqlite3_bind_int64(deleteTasks_, 1, static_cast<sqlite3_int64>(firstTask));
    sqlite3_bind_int64(deleteTasks_, 2, static_cast<sqlite3_int64>(lastTask));
    bindText(deleteTasks_, 3, jobId);
    step(deleteTasks_, "delete tasks");
    bindText(deleteJobLeases_, 1, jobId);
    step(deleteJobLeases_, "delete leases");
    bindText(deleteJob_, 1, jobId);
    step(deleteJob_, "delete job");
  });
}

void SqliteJobStore::updateTask(const Task& task) {
  record([this, id = task.id, state = task.state, attempts = task.attempts,
          notBefore = task.notBeforeMs, error = task.lastError, deps = joinIds(task.dependencies),
          relativeError = task.relativeError] {
    sqlite3_bind_int(updateTask_, 1, static_cast<int>(state));
    sqlite3_bind_int(updateTask_, 2, attempts);
    sqlite3_bind_int64(updateTask_, 3, notBefore);
    bindText(updateTask_, 4, error);
    bindText(updateTask_, 5, deps);
    sqlite3_bind_double(updateTask_, 6, relativeError);
    sqlite3_bind_int64(updateTask_, 7, static_cast<sqlite3_int64>(id));
    step(updateTask_, "update task");
  });
}

void SqliteJobStore::insertLease(const Lease& lease) {
  record([this, lease] {
    bindText(insertLease_, 1, lease.id);
    sqlite3_bind_int64(insertLease_, 2, static_cast<sqlite3_int64>(lease.taskId));
    bindText(insertLease_, 3, lease.jobId);
    bindText(insertLease_, 4, lease.workerId);
    sqlite3_bind_int64(insertLease_, 5, lease.deadlineMs);
    step(insertLease_, "insert lease");
  });
}

void SqliteJobStore::deleteLease(const std::string& leaseId) {
  record([this, leaseId] {
    bindText(deleteLease_, 1, leaseId);
    step(deleteLease_, "delete lease");
  });
}

StoredState SqliteJobStore::load() {
  sync();
  std::lock_guard commit(commitMutex_);
  StoredState state;
  sqlite3_stmt* jobs = prepare(
      "SELECT id, seq, spec, frame_start, frame_end, width, height, tile_size, spp, priority,"
      " max_attempts, channels, state, error, submitted_ms FROM jobs ORDER BY seq");
  while (sqlite3_step(jobs) == SQLITE_ROW) {
    JobRecord job;
    job.id = columnText(jobs, 0);
    job.seq = sqlite3_column_int64(jobs, 1);
    const std::string spec = columnText(jobs, 2);
    if (!job.spec.ParseFromString(spec)) {
      sqlite3_finalize(jobs);
      throw StoreError("job store: the stored spec of job " + job.id + " does not parse");
    }
    job.frameStart = sqlite3_column_int(jobs, 3);
    job.frameEnd = sqlite3_column_int(jobs, 4);
    job.width = sqlite3_column_int(jobs, 5);
    job.height = sqlite3_column_int(jobs, 6);
    job.tileSize = sqlite3_column_int(jobs, 7);
    job.samplesPerPixel = static_cast<uint32_t>(sqlite3_column_int64(jobs, 8));
    job.priority = static_cast<uint32_t>(sqlite3_column_int64(jobs, 9));
    job.maxAttempts = sqlite3_column_int(jobs, 10);
    job.channels = splitLines(columnText(jobs, 11));
    job.state = static_cast<v1::JobState>(sqlite3_column_int(jobs, 12));
    job.error = columnText(jobs, 13);
    job.submittedMs = sqlite3_column_int64(jobs, 14);
    state.jobs.push_back(std::move(job));
  }
  sqlite3_finalize(jobs);

  sqlite3_stmt* tasks = prepare(
      "SELECT id, job_id, kind, frame, x0, y0, x1, y1, sample_start, sample_end, deps, state,"
      " attempts, not_before, last_error, rel_error FROM tasks ORDER BY id");
  while (sqlite3_step(tasks) == SQLITE_ROW) {
    Task task;
    task.id = static_cast<TaskId>(sqlite3_column_int64(tasks, 0));
    task.jobId = columnText(tasks, 1);
    task.kind = static_cast<TaskKind>(sqlite3_column_int(tasks, 2));
    task.frame = sqlite3_column_int(tasks, 3);
    task.x0 = sqlite3_column_int(tasks, 4);
    task.y0 = sqlite3_column_int(tasks, 5);
    task.x1 = sqlite3_column_int(tasks, 6);
    task.y1 = sqlite3_column_int(tasks, 7);
    task.sampleStart = static_cast<uint32_t>(sqlite3_column_int64(tasks, 8));
    task.sampleEnd = static_cast<uint32_t>(sqlite3_column_int64(tasks, 9));
    task.dependencies = splitIds(columnText(tasks, 10));
    task.state = static_cast<TaskState>(sqlite3_column_int(tasks, 11));
    task.attempts = sqlite3_column_int(tasks, 12);
    task.notBeforeMs = sqlite3_column_int64(tasks, 13);
    task.lastError = columnText(tasks, 14);
    task.relativeError = sqlite3_column_double(tasks, 15);
    state.tasks.push_back(std::move(task));
  }
  sqlite3_finalize(tasks);

  sqlite3_stmt* leases =
      prepare("SELECT id, task_id, job_id, worker_id, deadline_ms FROM leases ORDER BY id");
  while (sqlite3_step(leases) == SQLITE_ROW) {
    Lease lease;
    lease.id = columnText(leases, 0);
    lease.taskId = static_cast<TaskId>(sqlite3_column_int64(leases, 1));
    lease.jobId = columnText(leases, 2);
    lease.workerId = columnText(leases, 3);
    lease.deadlineMs = sqlite3_column_int64(leases, 4);
    state.leases.push_back(std::move(lease));
  }
  sqlite3_finalize(leases);
  return state;
}

}  // namespace tessera::scheduler
