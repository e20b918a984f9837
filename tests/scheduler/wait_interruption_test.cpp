// interruptWaits(): a stopping master's long polls and housekeeping wake at once, without any
// change to the farm and without their timeouts passing.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "test_job.h"

namespace tessera::scheduler {
namespace {

// Far beyond any test's run: a wait that returns did not time out.
constexpr std::chrono::hours kForever{24};

TEST(WaitInterruption, WakesAWaiterForChangeWithoutAChangeOrTheClockMoving) {
  ManualClock clock;
  Scheduler scheduler(clock, nullptr, {});
  const int64_t start = clock.nowMs();
  const uint64_t seen = scheduler.changeCount();
  std::thread waiter([&] { scheduler.waitForChange(seen, kForever); });
  scheduler.interruptWaits();
  waiter.join();
  EXPECT_EQ(scheduler.changeCount(), seen);
  EXPECT_EQ(clock.nowMs(), start);
  EXPECT_TRUE(scheduler.waitsInterrupted());
}

TEST(WaitInterruption, WakesAWaiterForWork) {
  ManualClock clock;
  Scheduler scheduler(clock, nullptr, {});
  std::thread waiter([&] { scheduler.waitForWork(kForever); });
  scheduler.interruptWaits();
  waiter.join();
  EXPECT_FALSE(scheduler.lease("w1").has_value());  // woken with no work to hand out
}

TEST(WaitInterruption, LaterWaitsReturnAtOnceAndSchedulingGoesOn) {
  ManualClock clock;
  Scheduler scheduler(clock, nullptr, {});
  EXPECT_FALSE(scheduler.waitsInterrupted());
  scheduler.interruptWaits();
  scheduler.waitForWork(kForever);
  scheduler.waitForChange(scheduler.changeCount(), kForever);
  // Only the waits end: a job submitted now is still leased and completed.
  const std::string id = scheduler.submit(testing::smallJob(1));
  auto grant = scheduler.lease("w1");
  ASSERT_TRUE(grant.has_value());
  scheduler.complete(grant->lease.id);
  EXPECT_EQ(scheduler.status(id).tiles_done(), 1u);
}

}  // namespace
}  // namespace tessera::scheduler
