#include "scheduler/scheduler.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "scheduler/manual_clock.h"
#include "test_job.h"

namespace tessera::scheduler {
namespace {

SchedulerOptions testOptions() {
  SchedulerOptions options;
  options.leaseDurationMs = 10000;
  options.backoffBaseMs = 1000;
  options.backoffMaxMs = 4000;
  options.blocklistAfterFailures = 2;
  return options;
}

class SchedulerTest : public ::testing::Test {
 protected:
  ManualClock clock;
  Scheduler scheduler{clock, nullptr, testOptions()};

  // Leases and completes every ready tile, then runs every assembly; returns tiles completed.
  int drain(const std::string& worker = "w1") {
    int done = 0;
    while (auto grant = scheduler.lease(worker)) {
      scheduler.complete(grant->lease.id);
      ++done;
    }
    while (auto assembly = scheduler.takeAssembly())
      scheduler.finishAssembly(assembly->id, "frame");
    return done;
  }
};

TEST_F(SchedulerTest, JobCompletesWhenEveryTileAndFrameIsDone) {
  const std::string id = scheduler.submit(testing::smallJob(2));
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_QUEUED);
  EXPECT_EQ(scheduler.status(id).tiles_total(), 24u);
  // No frame can be assembled before its tiles are done.
  EXPECT_FALSE(scheduler.takeAssembly().has_value());
  EXPECT_EQ(drain(), 24);
  const v1::JobStatus status = scheduler.status(id);
  EXPECT_EQ(status.state(), v1::JOB_DONE);
  EXPECT_EQ(status.tiles_done(), 24u);
  EXPECT_EQ(status.frames_done(), 2u);
  EXPECT_EQ(scheduler.tilesAccepted(), 24u);
}

TEST_F(SchedulerTest, AssemblyBecomesReadyOnlyAfterTheLastTileOfItsFrame) {
  const std::string id = scheduler.submit(testing::smallJob(1));
  for (int i = 0; i < 11; ++i) scheduler.complete(scheduler.lease("w")->lease.id);
  EXPECT_FALSE(scheduler.takeAssembly().has_value());
  scheduler.complete(scheduler.lease("w")->lease.id);
  auto assembly = scheduler.takeAssembly();
  ASSERT_TRUE(assembly.has_value());
  EXPECT_EQ(assembly->kind, TaskKind::Assembly);
  EXPECT_EQ(scheduler.tilesOfFrame(id, 1).size(), 12u);
  for (const Task& tile : scheduler.tilesOfFrame(id, 1)) EXPECT_EQ(tile.state, TaskState::Done);
}

TEST_F(SchedulerTest, ResultIsAcceptedOnceAndASecondUploadIsRefused) {
  scheduler.submit(testing::smallJob());
  auto grant = scheduler.lease("w1");
  ASSERT_TRUE(grant.has_value());
  scheduler.complete(grant->lease.id);
  EXPECT_THROW(scheduler.complete(grant->lease.id), LeaseRefused);
  EXPECT_EQ(scheduler.tilesAccepted(), 1u);
}

TEST_F(SchedulerTest, UnknownLeaseIsRefused) {
  scheduler.submit(testing::smallJob());
  try {
    scheduler.complete("l-1-deadbeef");
    FAIL() << "an unknown lease was accepted";
  } catch (const LeaseRefused& refused) {
    EXPECT_EQ(refused.problem, LeaseProblem::Unknown);
    EXPECT_NE(std::string(refused.what()).find("unknown"), std::string::npos);
  }
}

TEST_F(SchedulerTest, ExpiredLeaseReturnsTaskToQueueAndItsResultIsRefused) {
  scheduler.submit(testing::smallJob());
  auto first = scheduler.lease("w1");
  ASSERT_TRUE(first.has_value());
  clock.advanceMs(10001);
  try {
    scheduler.complete(first->lease.id);
    FAIL() << "an expired lease was accepted";
  } catch (const LeaseRefused& refused) {
    EXPECT_EQ(refused.problem, LeaseProblem::Expired);
  }
  // The expired task goes back to the front of the queue at once, with a new lease.
  auto retry = scheduler.lease("w2");
  ASSERT_TRUE(retry.has_value());
  EXPECT_EQ(retry->task.id, first->task.id);
  EXPECT_EQ(retry->task.attempts, 1);
  EXPECT_NE(retry->lease.id, first->lease.id);
}

TEST_F(SchedulerTest, IdleWorkerBacksUpTheOldestTaskAndTheFirstResultWins) {
  const std::string id = scheduler.submit(testing::smallJob());
  // A fast worker does 11 tiles in 1 s each; the slow one holds the twelfth.
  auto slow = scheduler.lease("slow");
  for (int i = 0; i < 11; ++i) {
    auto grant = scheduler.lease("fast");
    clock.advanceMs(1000);
    scheduler.complete(grant->lease.id);
    scheduler.heartbeat("slow", {slow->lease.id});
  }
  // Nothing is ready, and the slow task has run for 11 s (> 5 s and > the 1 s mean).
  auto backup = scheduler.lease("fast");
  ASSERT_TRUE(backup.has_value());
  EXPECT_EQ(backup->task.id, slow->task.id);
  EXPECT_NE(backup->lease.id, slow->lease.id);
  // No third copy.
  EXPECT_FALSE(scheduler.lease("idle").has_value());
  clock.advanceMs(1000);
  scheduler.complete(backup->lease.id);
  // The slow copy is told to stop, and its result is refused: the tile is accepted once.
  EXPECT_EQ(scheduler.heartbeat("slow", {slow->lease.id}).stopLeaseIds.size(), 1u);
  EXPECT_THROW(scheduler.complete(slow->lease.id), LeaseRefused);
  EXPECT_EQ(scheduler.tilesAccepted(), 12u);
  EXPECT_EQ(scheduler.status(id).tasks_running(), 0u);
}

TEST_F(SchedulerTest, ABackedUpTaskSurvivesTheLossOfOneCopy) {
  scheduler.submit(testing::smallJob());
  std::vector<LeaseGrant> held;
  while (auto grant = scheduler.lease("w1")) held.push_back(*grant);
  ASSERT_EQ(held.size(), 12u);
  clock.advanceMs(6000);
  auto backup = scheduler.lease("w2");
  ASSERT_TRUE(backup.has_value());
  EXPECT_EQ(backup->task.id, held[0].task.id);
  // The first copy fails: the task is neither charged nor queued again, its backup carries on.
  EXPECT_TRUE(scheduler.fail(held[0].lease.id, "boom"));
  EXPECT_EQ(scheduler.task(backup->task.id).attempts, 0);
  EXPECT_EQ(scheduler.task(backup->task.id).state, TaskState::Leased);
  EXPECT_NO_THROW(scheduler.complete(backup->lease.id));
}

TEST_F(SchedulerTest, HeartbeatsKeepALeaseAliveBeyondItsFirstDeadline) {
  scheduler.submit(testing::smallJob());
  auto grant = scheduler.lease("w1");
  for (int i = 0; i < 5; ++i) {
    clock.advanceMs(8000);
    const HeartbeatResult beat = scheduler.heartbeat("w1", {grant->lease.id});
    EXPECT_TRUE(beat.stopLeaseIds.empty());
    EXPECT_EQ(beat.deadlineMs, clock.nowMs() + 10000);
  }
  EXPECT_NO_THROW(scheduler.complete(grant->lease.id));
}

TEST_F(SchedulerTest, HeartbeatForAnotherWorkersLeaseOrAnUnknownLeaseSaysStop) {
  scheduler.submit(testing::smallJob());
  auto grant = scheduler.lease("w1");
  const HeartbeatResult beat = scheduler.heartbeat("w2", {grant->lease.id, "l-nope"});
  EXPECT_EQ(beat.stopLeaseIds.size(), 2u);
}

TEST_F(SchedulerTest, FailuresRetryWithDoublingBackoffUpToTheAttemptLimit) {
  const std::string id = scheduler.submit(testing::smallJob(1, 1, 3));
  // Keep every other tile leased so only the failing one can come back.
  auto failing = scheduler.lease("w1");
  std::vector<LeaseGrant> others;
  while (auto grant = scheduler.lease("w2")) others.push_back(*grant);
  EXPECT_TRUE(scheduler.fail(failing->lease.id, "boom 1"));
  clock.advanceMs(999);
  EXPECT_FALSE(scheduler.lease("w3").has_value()) << "leased before the 1 s backoff";
  clock.advanceMs(1);
  auto second = scheduler.lease("w3");
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->task.id, failing->task.id);
  EXPECT_TRUE(scheduler.fail(second->lease.id, "boom 2"));
  clock.advanceMs(1999);
  EXPECT_FALSE(scheduler.lease("w3").has_value()) << "leased before the 2 s backoff";
  clock.advanceMs(1);
  auto third = scheduler.lease("w3");
  ASSERT_TRUE(third.has_value());
  EXPECT_FALSE(scheduler.fail(third->lease.id, "boom 3"));
  const v1::JobStatus status = scheduler.status(id);
  EXPECT_EQ(status.state(), v1::JOB_FAILED);
  EXPECT_NE(status.error().find("boom 3"), std::string::npos);
  EXPECT_NE(status.error().find("3 times"), std::string::npos);
  // The job's other leases ended with it.
  EXPECT_THROW(scheduler.complete(others.front().lease.id), LeaseRefused);
  EXPECT_EQ(scheduler.heartbeat("w2", {others.front().lease.id}).stopLeaseIds.size(), 1u);
}

TEST_F(SchedulerTest, WorkerFailingAJobRepeatedlyIsBlocklistedForThatJobOnly) {
  const std::string bad = scheduler.submit(testing::smallJob(1, 1, 10));
  scheduler.fail(scheduler.lease("flaky")->lease.id, "gpu fell off");
  clock.advanceMs(5000);
  scheduler.fail(scheduler.lease("flaky")->lease.id, "gpu fell off");
  clock.advanceMs(5000);
  auto healthy = scheduler.lease("healthy");  // another live worker exists
  ASSERT_TRUE(healthy.has_value());
  EXPECT_EQ(healthy->task.jobId, bad);
  EXPECT_FALSE(scheduler.lease("flaky").has_value());
  const std::string other = scheduler.submit(testing::smallJob());
  auto grant = scheduler.lease("flaky");
  ASSERT_TRUE(grant.has_value());
  EXPECT_EQ(grant->task.jobId, other);
}

TEST_F(SchedulerTest, BlocklistHoldingEveryLiveWorkerIsLiftedRatherThanStallingTheJob) {
  const std::string id = scheduler.submit(testing::smallJob(1, 1, 10));
  for (const char* worker : {"a", "a", "b", "b"}) {
    scheduler.fail(scheduler.lease(worker)->lease.id, "flaky");
    clock.advanceMs(5000);
  }
  // Both workers that are around are blocklisted: the job's attempt limit decides instead.
  auto grant = scheduler.lease("a");
  ASSERT_TRUE(grant.has_value());
  EXPECT_EQ(grant->task.jobId, id);
}

TEST_F(SchedulerTest, CancelStopsLeasedTasksAndDropsQueuedOnes) {
  const std::string id = scheduler.submit(testing::smallJob(2));
  auto grant = scheduler.lease("w1");
  scheduler.cancel(id);
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_CANCELLED);
  EXPECT_EQ(scheduler.heartbeat("w1", {grant->lease.id}).stopLeaseIds,
            std::vector<std::string>{grant->lease.id});
  try {
    scheduler.complete(grant->lease.id);
    FAIL() << "a result of a cancelled job was accepted";
  } catch (const LeaseRefused& refused) {
    EXPECT_EQ(refused.problem, LeaseProblem::JobEnded);
  }
  EXPECT_FALSE(scheduler.lease("w1").has_value());
  EXPECT_THROW(scheduler.cancel("j-404"), JobNotFound);
}

TEST_F(SchedulerTest, RunningTasksFollowPriorityWeights) {
  JobRecord big = testing::smallJob(20, 1);
  const std::string low = scheduler.submit(big);
  big.priority = 3;
  const std::string high = scheduler.submit(big);
  std::map<std::string, int> running;
  for (int i = 0; i < 40; ++i) running[scheduler.lease(fmt::format("w{}", i))->task.jobId]++;
  EXPECT_EQ(running[low], 10);
  EXPECT_EQ(running[high], 30);
}

TEST_F(SchedulerTest, EqualJobsShareWorkersEvenly) {
  const std::string a = scheduler.submit(testing::smallJob(5));
  const std::string b = scheduler.submit(testing::smallJob(5));
  std::map<std::string, int> running;
  for (int i = 0; i < 21; ++i) running[scheduler.lease("w")->task.jobId]++;
  EXPECT_EQ(running[a], 11);
  EXPECT_EQ(running[b], 10);
}

TEST_F(SchedulerTest, EtaFollowsTheTileRate) {
  const std::string id = scheduler.submit(testing::smallJob(1));
  EXPECT_LT(scheduler.status(id).eta_seconds(), 0.0);
  // 4 tiles in 2 seconds: 8 left at 2 tiles per second is 4 seconds.
  for (int i = 0; i < 4; ++i) {
    auto grant = scheduler.lease("w");
    clock.advanceMs(500);
    scheduler.complete(grant->lease.id);
  }
  EXPECT_DOUBLE_EQ(scheduler.status(id).eta_seconds(), 4.0);
}

TEST_F(SchedulerTest, ListsJobsInSubmissionOrderAndHidesFinishedOnRequest) {
  const std::string first = scheduler.submit(testing::smallJob());
  const std::string second = scheduler.submit(testing::smallJob());
  scheduler.cancel(first);
  ASSERT_EQ(scheduler.list(true).size(), 2u);
  EXPECT_EQ(scheduler.list(true)[0].job_id(), first);
  ASSERT_EQ(scheduler.list(false).size(), 1u);
  EXPECT_EQ(scheduler.list(false)[0].job_id(), second);
}

TEST(SchedulerFaults, EveryTileIsAssembledExactlyOnceUnderRandomFaults) {
  ManualClock clock;
  SchedulerOptions options = testOptions();
  options.blocklistAfterFailures = 1000;  // four workers: blocklisting would starve the job
  Scheduler scheduler(clock, nullptr, options);
  const std::string id = scheduler.submit(testing::smallJob(3, 1, 100));
  std::mt19937 random(7);
  std::map<TaskId, int> accepted;
  std::vector<LeaseGrant> held;
  for (int step = 0; step < 5000 && scheduler.status(id).state() != v1::JOB_DONE; ++step) {
    const int action = random() % 5;
    if (action <= 1) {
      if (auto grant = scheduler.lease("w" + std::to_string(random() % 4))) held.push_back(*grant);
    } else if (!held.empty()) {
      const size_t pick = random() % held.size();
      const LeaseGrant grant = held[pick];
      held.erase(held.begin() + pick);
      try {
        if (action == 2 || action == 3) {
          scheduler.complete(grant.lease.id);
          accepted[grant.task.id]++;
        } else {
          scheduler.fail(grant.lease.id, "random fault");
        }
      } catch (const LeaseRefused&) {
      }
    }
    clock.advanceMs(random() % 700);
    while (auto assembly = scheduler.takeAssembly()) scheduler.finishAssembly(assembly->id, "f");
  }
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_DONE);
  EXPECT_EQ(accepted.size(), 36u);
  for (const auto& [task, count] : accepted) EXPECT_EQ(count, 1) << "task " << task;
}

}  // namespace
}  // namespace tessera::scheduler
