// Retention: ended jobs beyond the newest `keep` are forgotten in memory and in the store, the
// most recent job is never forgotten (so ids are not handed out twice after a restart), and
// jobs that have not ended, or whose frame is being assembled, stay.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "scheduler/sqlite_job_store.h"
#include "scratch_store_test.h"
#include "test_job.h"

namespace tessera::scheduler {
namespace {

class JobRetention : public ScratchStoreTest {
 protected:
  // Renders and assembles every frame of every job.
  static void finishAll(Scheduler& scheduler) {
    while (auto grant = scheduler.lease("w1")) scheduler.complete(grant->lease.id);
    while (auto assembly = scheduler.takeAssembly()) scheduler.finishAssembly(assembly->id, "f");
  }
};

TEST_F(JobRetention, OnlyTheNewestEndedJobsAreKeptAndTheForgottenStayGoneAfterARestart) {
  std::vector<std::string> ids;
  {
    SqliteJobStore store(database());
    Scheduler scheduler(clock, &store);
    for (int i = 0; i < 5; ++i) ids.push_back(scheduler.submit(testing::smallJob()));
    finishAll(scheduler);
    const std::string running = scheduler.submit(testing::smallJob());  // not ended: kept
    ids.push_back(running);
    const auto forgotten = scheduler.forgetEndedJobs(2);
    EXPECT_EQ(forgotten, (std::vector<std::string>{ids[0], ids[1], ids[2]}));
    for (int i = 0; i < 3; ++i) EXPECT_THROW(scheduler.status(ids[i]), JobNotFound) << ids[i];
    for (int i = 3; i < 6; ++i) EXPECT_NO_THROW(scheduler.status(ids[i])) << ids[i];
    EXPECT_EQ(scheduler.list(true).size(), 3u);
    EXPECT_TRUE(scheduler.forgetEndedJobs(2).empty());  // nothing more to forget
  }
  SqliteJobStore store(database());
  const StoredState stored = store.load();
  ASSERT_EQ(stored.jobs.size(), 3u);
  EXPECT_EQ(stored.jobs[0].id, ids[3]);
  for (const Task& task : stored.tasks)
    EXPECT_NE(task.jobId, ids[0]) << "a forgotten job's task is still stored";
  Scheduler restarted(clock, &store);
  restarted.restore();
  EXPECT_THROW(restarted.status(ids[1]), JobNotFound);
  EXPECT_EQ(restarted.status(ids[5]).tiles_done(), 0u);
  // New work gets new ids, and the unfinished job finishes as before.
  const std::string next = restarted.submit(testing::smallJob());
  for (const auto& id : ids) EXPECT_NE(next, id);
  finishAll(restarted);
  EXPECT_EQ(restarted.status(ids[5]).state(), v1::JOB_DONE);
}

TEST_F(JobRetention, TheNewestJobAndAJobBeingAssembledAreNeverForgotten) {
  SqliteJobStore store(database());
  Scheduler scheduler(clock, &store);
  const std::string first = scheduler.submit(testing::smallJob(2));
  const std::string last = scheduler.submit(testing::smallJob());
  while (auto grant = scheduler.lease("w1")) scheduler.complete(grant->lease.id);
  auto frame1 = scheduler.takeAssembly();  // first's frame 1: being written
  ASSERT_TRUE(frame1);
  scheduler.cancel(first);
  while (auto assembly = scheduler.takeAssembly()) scheduler.finishAssembly(assembly->id, "f");
  ASSERT_EQ(scheduler.status(last).state(), v1::JOB_DONE);
  EXPECT_TRUE(scheduler.forgetEndedJobs(0).empty()) << "first is assembling, last is newest";
  scheduler.finishAssembly(frame1->id, "f");
  EXPECT_EQ(scheduler.forgetEndedJobs(0), std::vector<std::string>{first});
  EXPECT_NO_THROW(scheduler.status(last));
  const std::string next = scheduler.submit(testing::smallJob());
  EXPECT_NE(next, first);
  EXPECT_NE(next, last);
}

}  // namespace
}  // namespace tessera::scheduler
