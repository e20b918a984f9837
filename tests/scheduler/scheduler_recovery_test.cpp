// What the scheduler does when the master, not a worker, is at fault: an assembly that fails
// backs off, a job that failed can be retried, tiles lost from the spool are rendered again, and
// a master that stalled does not charge its stall to the tasks.
#include <gtest/gtest.h>

#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "test_job.h"

namespace tessera::scheduler {
namespace {

SchedulerOptions recoveryOptions() {
  SchedulerOptions options;
  options.leaseDurationMs = 10000;
  options.backoffBaseMs = 1000;
  options.backoffMaxMs = 8000;
  options.maxAssemblyAttempts = 6;
  return options;
}

class SchedulerRecovery : public ::testing::Test {
 protected:
  void finishTiles() {
    while (auto grant = scheduler.lease("w1")) scheduler.complete(grant->lease.id);
  }

  ManualClock clock;
  Scheduler scheduler{clock, nullptr, recoveryOptions()};
};

TEST_F(SchedulerRecovery, AFailedAssemblyWaitsOutADoublingBackoff) {
  const std::string id = scheduler.submit(testing::smallJob(1, 1, 2));
  finishTiles();
  int64_t expectedWait = 1000;
  for (int attempt = 1; attempt < 6; ++attempt) {
    auto assembly = scheduler.takeAssembly();
    ASSERT_TRUE(assembly) << "attempt " << attempt;
    scheduler.failAssembly(assembly->id, "No space left on device");
    EXPECT_EQ(scheduler.status(id).state(), v1::JOB_RUNNING) << "attempt " << attempt;
    // Not again at once, and not a millisecond before the backoff ends.
    EXPECT_FALSE(scheduler.takeAssembly()) << "attempt " << attempt;
    clock.advanceMs(expectedWait - 1);
    EXPECT_FALSE(scheduler.takeAssembly()) << "attempt " << attempt;
    clock.advanceMs(1);
    expectedWait = std::min<int64_t>(expectedWait * 2, 8000);
  }
  // The last of maxAssemblyAttempts (more than the job's two) fails the job.
  auto last = scheduler.takeAssembly();
  ASSERT_TRUE(last);
  scheduler.failAssembly(last->id, "No space left on device");
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_FAILED);
  EXPECT_NE(scheduler.status(id).error().find("No space left"), std::string::npos);
}

TEST_F(SchedulerRecovery, AFailedJobIsRetriedKeepingItsFinishedTiles) {
  const std::string id = scheduler.submit(testing::smallJob(2, 1, 1));
  for (int i = 0; i < 13; ++i) scheduler.complete(scheduler.lease("w1")->lease.id);
  const auto doomed = scheduler.lease("w1");
  EXPECT_FALSE(scheduler.fail(doomed->lease.id, "renderer crashed"));
  ASSERT_EQ(scheduler.status(id).state(), v1::JOB_FAILED);
  EXPECT_THROW(scheduler.lease("w1").value(), std::bad_optional_access);

  const v1::JobStatus retried = scheduler.retry(id);
  EXPECT_EQ(retried.state(), v1::JOB_RUNNING);
  EXPECT_EQ(retried.tiles_done(), 13u);
  EXPECT_TRUE(retried.error().empty());
  EXPECT_EQ(scheduler.task(doomed->task.id).attempts, 0);
  int leased = 0;
  while (auto grant = scheduler.lease("w1")) {
    scheduler.complete(grant->lease.id);
    ++leased;
  }
  EXPECT_EQ(leased, 24 - 13);  // only the unfinished tiles, each once
  while (auto assembly = scheduler.takeAssembly()) scheduler.finishAssembly(assembly->id, "f");
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_DONE);
  EXPECT_THROW(scheduler.retry(id), JobNotRetryable);
  EXPECT_THROW(scheduler.retry("j-404"), JobNotFound);
}

TEST_F(SchedulerRecovery, ACancelledJobCanBeRetried) {
  const std::string id = scheduler.submit(testing::smallJob(1));
  const auto held = scheduler.lease("w1");
  scheduler.cancel(id);
  EXPECT_THROW(scheduler.retry(scheduler.submit(testing::smallJob(1))), JobNotRetryable);
  EXPECT_EQ(scheduler.retry(id).state(), v1::JOB_QUEUED);
  EXPECT_THROW(scheduler.complete(held->lease.id), LeaseRefused);  // the old lease stays dead
  int leased = 0;
  while (auto grant = scheduler.lease("w1")) {
    if (grant->task.jobId != id) continue;
    scheduler.complete(grant->lease.id);
    ++leased;
  }
  EXPECT_EQ(leased, 12);
}

TEST_F(SchedulerRecovery, TilesLostFromTheSpoolAreRenderedAgainWithoutFailingTheFrame) {
  const std::string id = scheduler.submit(testing::smallJob(1, 1, 1));
  finishTiles();
  auto assembly = scheduler.takeAssembly();
  ASSERT_TRUE(assembly);
  const auto tiles = scheduler.tilesOfFrame(id, 1);
  scheduler.redoTiles(assembly->id, {tiles[2].id, tiles[7].id}, "spooled tile missing");
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_RUNNING);
  EXPECT_EQ(scheduler.status(id).tiles_done(), 10u);
  EXPECT_FALSE(scheduler.takeAssembly());  // waits for the two tiles
  std::vector<TaskId> again;
  while (auto grant = scheduler.lease("w1")) {
    again.push_back(grant->task.id);
    EXPECT_EQ(grant->task.attempts, 0);  // not the worker's fault: nothing charged
    scheduler.complete(grant->lease.id);
  }
  EXPECT_EQ(again, (std::vector<TaskId>{tiles[7].id, tiles[2].id}));
  auto second = scheduler.takeAssembly();
  ASSERT_TRUE(second);
  scheduler.finishAssembly(second->id, "frame");
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_DONE);
}

TEST(SchedulerStall, AMasterStallDoesNotChargeAttemptsToLeasedTasks) {
  ManualClock clock;
  SchedulerOptions options = recoveryOptions();
  options.stallThresholdMs = 2000;
  Scheduler scheduler(clock, nullptr, options);
  const std::string id = scheduler.submit(testing::smallJob(1, 1, 1));
  scheduler.expireLeases();
  const auto grant = scheduler.lease("w1");
  for (int i = 0; i < 5; ++i) {  // the housekeeper ticks; the worker beats
    clock.advanceMs(100);
    scheduler.expireLeases();
  }
  // The master stops for longer than a lease; the first call after it is a worker's.
  clock.advanceMs(30000);
  const HeartbeatResult beat = scheduler.heartbeat("w1", {grant->lease.id});
  EXPECT_TRUE(beat.stopLeaseIds.empty());
  scheduler.expireLeases();
  EXPECT_EQ(scheduler.task(grant->task.id).attempts, 0);
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_RUNNING);
  EXPECT_NO_THROW(scheduler.complete(grant->lease.id));
}

TEST(SchedulerStall, AWorkerThatStopsBeatingWhileTheMasterRunsStillLosesItsLease) {
  ManualClock clock;
  SchedulerOptions options = recoveryOptions();
  options.stallThresholdMs = 2000;
  Scheduler scheduler(clock, nullptr, options);
  scheduler.submit(testing::smallJob(1, 1, 3));
  const auto grant = scheduler.lease("w1");
  for (int i = 0; i < 120; ++i) {  // 12 s of ticks, no heartbeat
    clock.advanceMs(100);
    scheduler.expireLeases();
  }
  EXPECT_EQ(scheduler.task(grant->task.id).attempts, 1);
  EXPECT_THROW(scheduler.complete(grant->lease.id), LeaseRefused);
}

// A worker cut off by the network (or stopped) past its lease: the housekeeper keeps ticking, so
// the lease expires and its task is charged; the worker, alive all along, names the lease when it
// comes back.
class SchedulerExpiry : public ::testing::Test {
 protected:
  SchedulerExpiry() {
    SchedulerOptions options = recoveryOptions();
    options.stallThresholdMs = 2000;
    scheduler = std::make_unique<Scheduler>(clock, nullptr, options);
  }
  // Ticks the housekeeper until `grant`'s lease has expired.
  void cutOff(const LeaseGrant& grant) {
    for (int i = 0; i < 110; ++i) {  // 11 s of ticks, no heartbeat
      clock.advanceMs(100);
      scheduler->expireLeases();
    }
    ASSERT_THROW(scheduler->checkLease(grant.lease.id), LeaseRefused);
  }

  ManualClock clock;
  std::unique_ptr<Scheduler> scheduler;
};

TEST_F(SchedulerExpiry, ALeaseLostWhileItsWorkerWasAliveIsForgivenWhenTheWorkerBeatsAgain) {
  const std::string id = scheduler->submit(testing::smallJob(1, 1, 2));  // 2 attempts per task
  scheduler->expireLeases();
  // Five cuts in a row on the same task (a retry goes first), each longer than a lease: more
  // than its attempts.
  TaskId cutTask = 0;
  for (int cut = 0; cut < 5; ++cut) {
    const auto grant = scheduler->lease("w1");
    ASSERT_TRUE(grant) << "cut " << cut;
    if (cut == 0) cutTask = grant->task.id;
    ASSERT_EQ(grant->task.id, cutTask) << "cut " << cut;
    cutOff(*grant);
    ASSERT_EQ(scheduler->task(grant->task.id).attempts, 1) << "cut " << cut;
    const HeartbeatResult beat = scheduler->heartbeat("w1", {grant->lease.id});
    EXPECT_EQ(beat.stopLeaseIds, std::vector<std::string>{grant->lease.id});  // it stops
    EXPECT_EQ(scheduler->task(grant->task.id).attempts, 0) << "cut " << cut;
    scheduler->heartbeat("w1", {grant->lease.id});  // forgiven once, not twice
    EXPECT_EQ(scheduler->task(grant->task.id).attempts, 0) << "cut " << cut;
    ASSERT_EQ(scheduler->status(id).state(), v1::JOB_RUNNING) << "cut " << cut;
  }
  while (auto grant = scheduler->lease("w1")) scheduler->complete(grant->lease.id);
  EXPECT_EQ(scheduler->status(id).tiles_done(), scheduler->status(id).tiles_total());
}

TEST_F(SchedulerExpiry, AResultSentUnderTheExpiredLeaseIsForgivenToo) {
  scheduler->submit(testing::smallJob(1, 1, 2));
  const auto grant = scheduler->lease("w1");
  cutOff(*grant);
  EXPECT_FALSE(scheduler->forgiveExpiry(grant->lease.id, "w2"));  // not w2's lease
  EXPECT_EQ(scheduler->task(grant->task.id).attempts, 1);
  EXPECT_TRUE(scheduler->forgiveExpiry(grant->lease.id, "w1"));
  EXPECT_EQ(scheduler->task(grant->task.id).attempts, 0);
  EXPECT_FALSE(scheduler->forgiveExpiry(grant->lease.id, "w1"));
}

TEST_F(SchedulerExpiry, WorkersThatNeverComeBackStillUseUpTheTasksAttempts) {
  // A tile that crashes every worker: each one's lease expires and nobody names it again.
  const std::string id = scheduler->submit(testing::smallJob(1, 1, 2));
  const auto first = scheduler->lease("w1");
  cutOff(*first);
  // Another worker naming w1's lease gives nothing back.
  scheduler->heartbeat("w2", {first->lease.id});
  EXPECT_EQ(scheduler->task(first->task.id).attempts, 1);
  std::optional<LeaseGrant> second;
  while ((second = scheduler->lease("w2")) && second->task.id != first->task.id)
    scheduler->complete(second->lease.id);
  ASSERT_TRUE(second);
  cutOff(*second);
  EXPECT_EQ(scheduler->status(id).state(), v1::JOB_FAILED);
  // Too late once the job has failed: `tessera retry` is the way back.
  EXPECT_FALSE(scheduler->forgiveExpiry(second->lease.id, "w2"));
}

}  // namespace
}  // namespace tessera::scheduler
