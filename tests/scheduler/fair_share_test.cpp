// Weighted fair share (stride scheduling, see Scheduler::JobEntry::virtualTime): among the jobs
// with ready work, a job of priority p gets p shares of the leases, with one worker that finishes
// each tile before asking again as with a thousand that hold theirs; ties go to the earlier job.
// A job that starts contending (submitted late, resumed, given ready work again) starts at the
// others' virtual time, so it gets its share from then on, never a burst for the time before.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "test_job.h"

namespace tessera::scheduler {
namespace {

SchedulerOptions fairShareOptions() {
  SchedulerOptions options;
  options.backupMinAgeMs = 0;  // only fair-share leases here
  return options;
}

class FairShare : public ::testing::Test {
 protected:
  // One worker: each lease is finished before the next is asked for, so no job ever has a task
  // running when the scheduler chooses. Returns the job of each lease, in order.
  std::vector<std::string> leaseAndFinish(int count) {
    std::vector<std::string> jobs;
    for (int i = 0; i < count; ++i) {
      auto grant = scheduler.lease("w1");
      if (!grant) break;
      scheduler.complete(grant->lease.id);
      jobs.push_back(grant->task.jobId);
    }
    return jobs;
  }

  static int countOf(const std::vector<std::string>& jobs, const std::string& id) {
    return static_cast<int>(std::count(jobs.begin(), jobs.end(), id));
  }

  // The largest gap, over every prefix of `jobs`, between a job's leases and its exact share.
  static double worstLag(const std::vector<std::string>& jobs, const std::string& id,
                         double share) {
    double worst = 0;
    int got = 0;
    for (size_t n = 1; n <= jobs.size(); ++n) {
      got += jobs[n - 1] == id;
      worst = std::max(worst, std::abs(got - share * static_cast<double>(n)));
    }
    return worst;
  }

  ManualClock clock;
  Scheduler scheduler{clock, nullptr, fairShareOptions()};
};

TEST_F(FairShare, OneWorkerGivesPriority100AHundredTimesTheLeasesOfPriority1) {
  const std::string low = scheduler.submit(testing::smallJob(2, 1));
  const std::string high = scheduler.submit(testing::smallJob(20, 100));  // 240 tiles
  const auto jobs = leaseAndFinish(202);
  ASSERT_EQ(jobs.size(), 202u);
  // The earlier job wins the tie at the start, then high runs until its 100 leases cost what
  // low's one did: low, 100 x high, low, 100 x high.
  EXPECT_EQ(countOf(jobs, high), 200);
  EXPECT_EQ(jobs[0], low);
  EXPECT_EQ(jobs[101], low);
  // With two jobs, no prefix is a whole lease off the exact share.
  EXPECT_LT(worstLag(jobs, high, 100.0 / 101), 1.0);
}

TEST_F(FairShare, EqualPrioritiesAlternateOnOneWorker) {
  const std::string a = scheduler.submit(testing::smallJob(2));
  const std::string b = scheduler.submit(testing::smallJob(2));
  std::string order;
  for (const auto& job : leaseAndFinish(20)) order += job == a ? 'a' : 'b';
  EXPECT_EQ(order, "abababababababababab");
}

TEST_F(FairShare, ThreeJobsOneTwoFourGetSevenths) {
  const std::string one = scheduler.submit(testing::smallJob(2, 1));
  const std::string two = scheduler.submit(testing::smallJob(4, 2));
  const std::string four = scheduler.submit(testing::smallJob(6, 4));
  const auto jobs = leaseAndFinish(70);
  ASSERT_EQ(jobs.size(), 70u);
  EXPECT_NEAR(countOf(jobs, one), 10, 1);
  EXPECT_NEAR(countOf(jobs, two), 20, 1);
  EXPECT_NEAR(countOf(jobs, four), 40, 1);
  // Stride scheduling keeps every prefix within a lease or two of the exact share.
  EXPECT_LT(worstLag(jobs, one, 1.0 / 7), 2.0);
  EXPECT_LT(worstLag(jobs, two, 2.0 / 7), 2.0);
  EXPECT_LT(worstLag(jobs, four, 4.0 / 7), 2.0);
}

TEST_F(FairShare, AThousandWorkersHoldingTheirLeasesSplitByPriority) {
  const std::string low = scheduler.submit(testing::smallJob(10, 1));
  const std::string high = scheduler.submit(testing::smallJob(90, 100));  // 1,080 tiles
  std::vector<std::string> jobs;
  for (int w = 0; w < 1000; ++w) jobs.push_back(scheduler.lease(fmt::format("w{}", w))->task.jobId);
  EXPECT_EQ(countOf(jobs, high), 990);  // 1000 * 100 / 101 = 990.1
  EXPECT_EQ(scheduler.status(low).tasks_running(), 10u);
}

TEST_F(FairShare, AJobSubmittedLateGetsItsShareNotABurst) {
  const std::string early = scheduler.submit(testing::smallJob(10));
  ASSERT_EQ(leaseAndFinish(30).size(), 30u);
  const std::string late = scheduler.submit(testing::smallJob(10));
  // Starting at the early job's virtual time, the late one alternates with it (the early job
  // wins the first tie) instead of taking the next 30 leases to catch up.
  const auto jobs = leaseAndFinish(20);
  EXPECT_EQ(countOf(jobs, late), 10);
  EXPECT_EQ(jobs[0], early);
  EXPECT_LT(worstLag(jobs, late, 0.5), 1.0);
}

TEST_F(FairShare, AJobThatRanOutOfWorkBanksNoCredit) {
  const std::string brief = scheduler.submit(testing::smallJob(1));  // 12 tiles
  const std::string longer = scheduler.submit(testing::smallJob(10));
  // They alternate until brief has no ready tile left, then longer runs alone for a while.
  const auto first = leaseAndFinish(23 + 30);
  EXPECT_EQ(countOf(first, brief), 12);
  EXPECT_EQ(first[22], brief);
  // Brief's frame is rendered again: it gets half of the leases from now on, not all of them
  // until it has caught up on the 30 it could not use.
  ASSERT_EQ(scheduler.requeue(brief, {1, std::nullopt, std::nullopt}), 12);
  const auto jobs = leaseAndFinish(20);
  EXPECT_EQ(countOf(jobs, brief), 10);
  EXPECT_LT(worstLag(jobs, brief, 0.5), 1.0);
}

TEST_F(FairShare, AResumedJobBanksNoCreditForTheTimeItWasPaused) {
  const std::string paused = scheduler.submit(testing::smallJob(10));
  const std::string other = scheduler.submit(testing::smallJob(10));
  scheduler.pause(paused);
  const auto alone = leaseAndFinish(30);
  EXPECT_EQ(countOf(alone, other), 30);
  scheduler.resume(paused);
  const auto jobs = leaseAndFinish(20);
  EXPECT_EQ(countOf(jobs, paused), 10);
  EXPECT_LT(worstLag(jobs, paused, 0.5), 1.0);
}

}  // namespace
}  // namespace tessera::scheduler
