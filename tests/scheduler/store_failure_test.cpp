// A full disk must not stop the master: a commit that fails gives the caller a StoreError, the
// scheduler keeps serving, and the pending batches are committed whole once space returns.
// The disk fills for real: a child process lowers RLIMIT_FSIZE below the database's WAL, so
// SQLite's writes fail as they would on a full file system.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "crash_copy.h"
#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "scheduler/sqlite_job_store.h"
#include "test_job.h"

namespace tessera::scheduler {
namespace {

// Exit codes of the child, one per broken promise.
enum Outcome : int {
  kOk = 0,
  kNeverFailed = 10,
  kNotServing = 11,
  kNotCommittedAfterSpaceReturned = 12,
  kLostAfterRestart = 13,
  kOtherError = 14,
};

int fillTheDiskThenFreeIt(const std::filesystem::path& database) {
  ManualClock clock;
  SqliteJobStore store(database);
  Scheduler scheduler(clock, &store);
  JobRecord job = testing::smallJob(1);
  job.width = 1024;
  job.height = 1024;  // 1024 tiles
  const std::string id = scheduler.submit(job);

  // Leave a little room above what the files hold now.
  uintmax_t largest = 0;
  for (const auto& entry : std::filesystem::directory_iterator(database.parent_path()))
    largest = std::max(largest, entry.file_size());
  signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead of killing
  rlimit limit{};
  getrlimit(RLIMIT_FSIZE, &limit);
  const rlimit roomy = limit;
  limit.rlim_cur = largest + 64 * 1024;
  setrlimit(RLIMIT_FSIZE, &limit);

  std::set<TaskId> acknowledged, refused;
  int failures = 0;
  for (int i = 0; i < 1024; ++i) {
    auto grant = scheduler.lease("w1");
    if (!grant) return kNotServing;
    try {
      scheduler.complete(grant->lease.id);
      acknowledged.insert(grant->task.id);
    } catch (const StoreError& error) {
      if (failures++ == 0) std::fprintf(stderr, "refused as expected: %s\n", error.what());
      refused.insert(grant->task.id);
      if (failures >= 20) break;
    }
  }
  if (failures == 0) return kNeverFailed;
  // Still serving: status, new leases and a whole further operation (a fresh batch).
  if (scheduler.status(id).tiles_done() != acknowledged.size() + refused.size()) return kNotServing;
  auto more = scheduler.lease("w2");
  if (!more) return kNotServing;

  // Space returns: the next sync commits every pending batch, in order.
  setrlimit(RLIMIT_FSIZE, &roomy);
  try {
    scheduler.complete(more->lease.id);
  } catch (const StoreError& error) {
    std::fprintf(stderr, "still failing: %s\n", error.what());
    return kNotCommittedAfterSpaceReturned;
  }
  acknowledged.insert(more->task.id);

  std::map<TaskId, TaskState> states;
  for (const Task& task : testing::loadCrashCopy(database).tasks) states[task.id] = task.state;
  for (TaskId task : acknowledged)
    if (states[task] != TaskState::Done) return kLostAfterRestart;
  for (TaskId task : refused)
    if (states[task] != TaskState::Done) return kNotCommittedAfterSpaceReturned;
  return kOk;
}

TEST(StoreFailure, AFullDiskRefusesTheCommitKeepsTheMasterServingAndCommitsOnceSpaceReturns) {
  const auto directory =
      std::filesystem::temp_directory_path() / fmt::format("tessera-store-failure-{}", getpid());
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  const pid_t child = fork();
  if (child == 0) {
    int outcome = kOtherError;
    try {
      outcome = fillTheDiskThenFreeIt(directory / "jobs.db");
    } catch (const std::exception& error) {
      std::fprintf(stderr, "unexpected: %s\n", error.what());
    }
    _exit(outcome);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_FALSE(WIFSIGNALED(status)) << "the master died of signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), kOk);
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace tessera::scheduler
