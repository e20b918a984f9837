#include "scheduler/sqlite_job_store.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "crash_copy.h"
#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "scratch_store_test.h"
#include "test_job.h"

namespace tessera::scheduler {
namespace {

class RestartTest : public ScratchStoreTest {};

TEST_F(RestartTest, RestartedMasterResumesWithoutRedoingFinishedTiles) {
  std::string id;
  std::set<TaskId> finished;
  std::string heldLease;
  TaskId heldTask = 0;
  {
    SqliteJobStore store(database());
    Scheduler before(clock, &store);
    id = before.submit(testing::smallJob(2));
    for (int i = 0; i < 15; ++i) {
      auto grant = before.lease("w1");
      before.complete(grant->lease.id);
      finished.insert(grant->task.id);
    }
    auto assembly = before.takeAssembly();  // frame 1 is complete...
    ASSERT_TRUE(assembly.has_value());      // ...but the master dies while assembling it
    auto held = before.lease("w2");         // a live worker holds this lease across the restart
    heldLease = held->lease.id;
    heldTask = held->task.id;
    before.lease("w3");  // and this worker dies with the master
  }
  SqliteJobStore store(database());
  Scheduler after(clock, &store);
  after.restore();
  v1::JobStatus status = after.status(id);
  EXPECT_EQ(status.state(), v1::JOB_RUNNING);
  EXPECT_EQ(status.tiles_done(), 15u);
  EXPECT_EQ(status.tiles_total(), 24u);
  // The interrupted assembly is ready again.
  auto assembly = after.takeAssembly();
  ASSERT_TRUE(assembly.has_value());
  EXPECT_EQ(assembly->frame, 1);
  after.finishAssembly(assembly->id, "out/shot.0001.exr");
  // The live worker's result is still accepted after the restart.
  EXPECT_NO_THROW(after.complete(heldLease));
  // The dead worker's lease was kept too; its task returns once that lease expires.
  clock.advanceMs(15000);
  std::set<TaskId> leasedAgain;
  while (auto grant = after.lease("w4")) {
    leasedAgain.insert(grant->task.id);
    after.complete(grant->lease.id);
  }
  EXPECT_EQ(leasedAgain.size(), 24u - 15u - 1u);
  for (TaskId task : leasedAgain) {
    EXPECT_FALSE(finished.count(task)) << "finished tile " << task << " leased again";
    EXPECT_NE(task, heldTask);
  }
  while (auto next = after.takeAssembly()) after.finishAssembly(next->id, "out/shot.0002.exr");
  status = after.status(id);
  EXPECT_EQ(status.state(), v1::JOB_DONE);
  EXPECT_EQ(status.outputs_size(), 2);
}

TEST_F(RestartTest, FinalStatesErrorsAndSpecsSurviveARestart) {
  std::string cancelled, failed;
  {
    SqliteJobStore store(database());
    Scheduler before(clock, &store);
    JobRecord job = testing::smallJob(1, 7, 1);
    job.spec.set_name("named job");
    cancelled = before.submit(job);
    failed = before.submit(testing::smallJob(1, 1, 1));
    before.cancel(cancelled);
    before.fail(before.lease("w")->lease.id, "scene exploded");
  }
  SqliteJobStore store(database());
  Scheduler after(clock, &store);
  after.restore();
  EXPECT_EQ(after.status(cancelled).state(), v1::JOB_CANCELLED);
  EXPECT_EQ(after.status(cancelled).name(), "named job");
  EXPECT_EQ(after.status(cancelled).priority(), 7u);
  EXPECT_EQ(after.status(failed).state(), v1::JOB_FAILED);
  EXPECT_NE(after.status(failed).error().find("scene exploded"), std::string::npos);
  EXPECT_FALSE(after.lease("w").has_value());
  // New jobs get fresh ids and task ids after a restart.
  const std::string next = after.submit(testing::smallJob());
  EXPECT_EQ(next, "j-3");
  auto grant = after.lease("w");
  ASSERT_TRUE(grant.has_value());
  EXPECT_EQ(grant->task.jobId, next);
}

TEST_F(RestartTest, BackoffOfARetrySurvivesARestart) {
  TaskId retried = 0;
  {
    SqliteJobStore store(database());
    Scheduler before(clock, &store);
    before.submit(testing::smallJob(1, 1, 5));
    auto grant = before.lease("w");
    retried = grant->task.id;
    before.fail(grant->lease.id, "transient");
  }
  SqliteJobStore store(database());
  Scheduler after(clock, &store);
  after.restore();
  int leased = 0;
  while (auto grant = after.lease("w")) {
    EXPECT_NE(grant->task.id, retried);
    ++leased;
  }
  EXPECT_EQ(leased, 11);
  clock.advanceMs(500);
  auto grant = after.lease("w");
  ASSERT_TRUE(grant.has_value());
  EXPECT_EQ(grant->task.id, retried);
  EXPECT_EQ(grant->task.attempts, 1);
}

TEST(SqliteJobStore, UnopenablePathIsAClearError) {
  try {
    SqliteJobStore store("/nonexistent-dir/for/sure/jobs.db");
    FAIL() << "opened a database in a missing directory";
  } catch (const StoreError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent-dir/for/sure/jobs.db"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace tessera::scheduler

namespace tessera::scheduler {
namespace {

// A lease is stored by the periodic flush, only if still held then: a crash before it forgets
// the lease (the task is leased again), while every accepted result is committed before
// complete() returns.
TEST_F(RestartTest, LeasesAreStoredByTheFlushIfStillHeldAndResultsAreCommittedAtOnce) {
  SqliteJobStore store(database());
  Scheduler scheduler(clock, &store);
  scheduler.submit(testing::smallJob());
  auto first = scheduler.lease("w");
  auto second = scheduler.lease("w");
  {
    const StoredState seen = testing::loadCrashCopy(database());
    EXPECT_TRUE(seen.leases.empty());
    ASSERT_EQ(seen.tasks.size(), 13u);
  }
  scheduler.complete(first->lease.id);
  {
    const StoredState seen = testing::loadCrashCopy(database());
    EXPECT_TRUE(seen.leases.empty());  // a lease that ended before the flush is never written
    EXPECT_EQ(seen.tasks[first->task.id - 1].state, TaskState::Done);
    EXPECT_EQ(seen.tasks[second->task.id - 1].state, TaskState::Ready);
  }
  auto third = scheduler.lease("w");
  scheduler.expireLeases();  // the master's periodic flush stores the leases still held
  {
    const StoredState seen = testing::loadCrashCopy(database());
    ASSERT_EQ(seen.leases.size(), 2u);
    EXPECT_EQ(seen.tasks[second->task.id - 1].state, TaskState::Leased);
    EXPECT_EQ(seen.tasks[third->task.id - 1].state, TaskState::Leased);
  }
  scheduler.complete(second->lease.id);  // a stored lease is deleted with its completion
  const StoredState seen = testing::loadCrashCopy(database());
  ASSERT_EQ(seen.leases.size(), 1u);
  EXPECT_EQ(seen.leases[0].id, third->lease.id);
}

// The store keeps its file locked while open, so a second master on the same data directory is
// refused with a clear error instead of both writing the same jobs.
TEST_F(RestartTest, ASecondStoreOnAnOpenDatabaseIsRefused) {
  SqliteJobStore store(database());
  store.updateJobPriority("j-1", 2);
  store.sync();
  try {
    SqliteJobStore second(database());
    FAIL() << "a second store opened a locked database";
  } catch (const StoreError& error) {
    EXPECT_NE(std::string(error.what()).find(database().string()), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("locked by another process"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace tessera::scheduler
