// Job control on the scheduler alone: a paused job leases nothing (also after a restart) while
// others proceed, its leased tasks still finish; requeue renders exactly the chosen tiles again
// and assembles their frame again; priority changes the order of leases; bad requests name the
// field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "scheduler/sqlite_job_store.h"
#include "test_job.h"

namespace tessera::scheduler {
namespace {

SchedulerOptions controlOptions() {
  SchedulerOptions options;
  options.leaseDurationMs = 10000;
  options.backoffBaseMs = 1000;
  options.backoffMaxMs = 4000;
  return options;
}

class JobControl : public ::testing::Test {
 protected:
  // Leases and completes every ready tile of any job, then runs every assembly.
  std::map<std::string, int> drain() {
    std::map<std::string, int> tilesByJob;
    while (auto grant = scheduler.lease("w1")) {
      scheduler.complete(grant->lease.id);
      tilesByJob[grant->task.jobId]++;
    }
    while (auto assembly = scheduler.takeAssembly())
      scheduler.finishAssembly(assembly->id, "frame");
    return tilesByJob;
  }

  ManualClock clock;
  Scheduler scheduler{clock, nullptr, controlOptions()};
};

TEST_F(JobControl, APausedJobLeasesNothingWhileAnotherProceedsAndFinishesAfterResume) {
  const std::string paused = scheduler.submit(testing::smallJob(2));
  const std::string other = scheduler.submit(testing::smallJob(1));
  EXPECT_EQ(scheduler.pause(paused).state(), v1::JOB_PAUSED);
  EXPECT_EQ(scheduler.pause(paused).state(), v1::JOB_PAUSED);  // idempotent
  const auto first = drain();
  EXPECT_EQ(first.count(paused), 0u);
  EXPECT_EQ(first.at(other), 12);
  EXPECT_EQ(scheduler.status(other).state(), v1::JOB_DONE);
  EXPECT_EQ(scheduler.status(paused).tiles_done(), 0u);
  // A paused job with nothing done resumes as queued, then runs to the end.
  EXPECT_EQ(scheduler.resume(paused).state(), v1::JOB_QUEUED);
  EXPECT_EQ(drain().at(paused), 24);
  EXPECT_EQ(scheduler.status(paused).state(), v1::JOB_DONE);
  // Pausing or resuming an ended job changes nothing.
  EXPECT_EQ(scheduler.pause(paused).state(), v1::JOB_DONE);
  EXPECT_EQ(scheduler.resume(paused).state(), v1::JOB_DONE);
}

TEST_F(JobControl, LeasedTasksOfAPausedJobFinishAndNoNewOneStarts) {
  const std::string id = scheduler.submit(testing::smallJob(1));
  auto a = scheduler.lease("w1");
  auto b = scheduler.lease("w2");
  ASSERT_TRUE(a && b);
  scheduler.pause(id);
  EXPECT_FALSE(scheduler.lease("w3")) << "no new task of a paused job starts";
  // Nor a backup copy of a long-running one.
  clock.advanceMs(9000);
  scheduler.heartbeat("w1", {a->lease.id});
  scheduler.heartbeat("w2", {b->lease.id});
  EXPECT_FALSE(scheduler.lease("w3"));
  scheduler.complete(a->lease.id);
  EXPECT_TRUE(scheduler.fail(b->lease.id, "out of memory"));
  const v1::JobStatus status = scheduler.status(id);
  EXPECT_EQ(status.state(), v1::JOB_PAUSED);
  EXPECT_EQ(status.tiles_done(), 1u);
  EXPECT_EQ(status.tasks_running(), 0u);
  clock.advanceMs(5000);  // past the failed task's backoff
  EXPECT_FALSE(scheduler.lease("w3"));
  EXPECT_EQ(scheduler.resume(id).state(), v1::JOB_RUNNING);
  EXPECT_EQ(drain().at(id), 11);
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_DONE);
}

TEST_F(JobControl, PauseAndPrioritySurviveARestart) {
  const auto database = std::filesystem::temp_directory_path() /
                        ("tessera-job-control-" + std::to_string(getpid()) + ".db");
  std::filesystem::remove(database);
  std::string id;
  {
    SqliteJobStore store(database);
    Scheduler first(clock, &store, controlOptions());
    id = first.submit(testing::smallJob(1));
    first.submit(testing::smallJob(1));
    first.complete(first.lease("w1")->lease.id);
    first.pause(id);
    first.setPriority(id, 7);
  }
  SqliteJobStore store(database);
  Scheduler restarted(clock, &store, controlOptions());
  restarted.restore();
  EXPECT_EQ(restarted.status(id).state(), v1::JOB_PAUSED);
  EXPECT_EQ(restarted.status(id).priority(), 7u);
  for (int i = 0; i < 12; ++i) {
    auto grant = restarted.lease("w1");
    ASSERT_TRUE(grant);
    EXPECT_NE(grant->task.jobId, id) << "a restarted master leased a paused job's tile";
    restarted.complete(grant->lease.id);
  }
  EXPECT_FALSE(restarted.lease("w1"));
  EXPECT_EQ(restarted.resume(id).state(), v1::JOB_RUNNING);  // one tile was done
  int leased = 0;
  while (auto grant = restarted.lease("w1")) {
    restarted.complete(grant->lease.id);
    ++leased;
  }
  EXPECT_EQ(leased, 11);
  std::filesystem::remove(database);
}

TEST_F(JobControl, RequeueOfATileRendersExactlyThatTileAndAssemblesItsFrameAgain) {
  const std::string id = scheduler.submit(testing::smallJob(2));
  // Frame 1 finished and assembled, frame 2 not started.
  for (int i = 0; i < 12; ++i) scheduler.complete(scheduler.lease("w1")->lease.id);
  auto assembly = scheduler.takeAssembly();
  ASSERT_TRUE(assembly);
  scheduler.finishAssembly(assembly->id, "out/shot.0001.exr");
  ASSERT_EQ(scheduler.status(id).frames_done(), 1u);
  const std::vector<TaskView> tiles = scheduler.tasksOf(id, 1);
  const TaskView& chosen = tiles.at(5);
  ASSERT_EQ(chosen.tile, 5u);
  EXPECT_EQ(scheduler.requeue(id, {1, 5u, std::nullopt}), 1);
  // Requeueing it again while it waits changes nothing.
  EXPECT_EQ(scheduler.requeue(id, {std::nullopt, std::nullopt, chosen.task.id}), 0);
  v1::JobStatus status = scheduler.status(id);
  EXPECT_EQ(status.frames_done(), 0u);
  EXPECT_EQ(status.tiles_done(), 11u);
  EXPECT_EQ(status.outputs_size(), 0);
  // The requeued tile goes first, before frame 2's tiles.
  auto again = scheduler.lease("w1");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->task.id, chosen.task.id);
  scheduler.complete(again->lease.id);
  assembly = scheduler.takeAssembly();
  ASSERT_TRUE(assembly);
  EXPECT_EQ(assembly->frame, 1);
  scheduler.finishAssembly(assembly->id, "out/shot.0001.exr");
  const auto rest = drain();
  EXPECT_EQ(rest.at(id), 12) << "only frame 2's tiles were left";
  status = scheduler.status(id);
  EXPECT_EQ(status.state(), v1::JOB_DONE);
  EXPECT_EQ(status.frames_done(), 2u);
  // A done job can be requeued: the frame's tiles render again and it ends done again.
  EXPECT_EQ(scheduler.requeue(id, {2, std::nullopt, std::nullopt}), 12);
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_RUNNING);
  EXPECT_EQ(drain().at(id), 12);
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_DONE);
  EXPECT_EQ(scheduler.status(id).frames_done(), 2u);
}

TEST_F(JobControl, RequeueRefusesAFrameBeingAssembledAndAFailedJob) {
  const std::string id = scheduler.submit(testing::smallJob(1, 1, 1));
  for (int i = 0; i < 12; ++i) scheduler.complete(scheduler.lease("w1")->lease.id);
  auto assembly = scheduler.takeAssembly();
  ASSERT_TRUE(assembly);
  EXPECT_THROW(scheduler.requeue(id, {1, std::nullopt, std::nullopt}), ControlRefused);
  scheduler.failAssembly(assembly->id, "disk full");
  const std::string failing = scheduler.submit(testing::smallJob(1, 1, 1));
  auto grant = scheduler.lease("w1");
  ASSERT_TRUE(grant);
  ASSERT_EQ(grant->task.jobId, failing);
  EXPECT_FALSE(scheduler.fail(grant->lease.id, "segfault"));
  ASSERT_EQ(scheduler.status(failing).state(), v1::JOB_FAILED);
  EXPECT_THROW(scheduler.requeue(failing, {1, std::nullopt, std::nullopt}), ControlRefused);
}

TEST_F(JobControl, BadRequestsNameTheField) {
  const std::string id = scheduler.submit(testing::smallJob(2));
  auto message = [&](const std::function<void()>& call) -> std::string {
    try {
      call();
    } catch (const InvalidControl& invalid) {
      return invalid.what();
    }
    return "no error";
  };
  EXPECT_NE(message([&] {
              scheduler.requeue(id, {3, std::nullopt, std::nullopt});
            }).find("frame: job j-1 has no frame 3"),
            std::string::npos);
  EXPECT_NE(message([&] {
              scheduler.requeue(id, {1, 12u, std::nullopt});
            }).find("tile: frame 1 of job j-1 has tiles 0 to 11, not 12"),
            std::string::npos);
  EXPECT_NE(message([&] {
              scheduler.requeue(id, {std::nullopt, std::nullopt, 13});
            }).find("task_id: job j-1 has no tile task 13"),  // 13 is frame 1's assembly
            std::string::npos);
  EXPECT_NE(message([&] { scheduler.requeue(id, {}); }).find("frame:"), std::string::npos);
  EXPECT_NE(message([&] { scheduler.setPriority(id, 0); }).find("priority: 0 is outside 1..100"),
            std::string::npos);
  EXPECT_NE(message([&] { scheduler.setPriority(id, 101); }).find("priority"), std::string::npos);
  EXPECT_NE(message([&] { scheduler.tasksOf(id, 9); }).find("frame: job j-1 has no frame 9"),
            std::string::npos);
  EXPECT_THROW(scheduler.pause("j-9"), JobNotFound);
  EXPECT_THROW(scheduler.requeue("j-9", {1, std::nullopt, std::nullopt}), JobNotFound);
  EXPECT_THROW(scheduler.setPriority("j-9", 2), JobNotFound);
  // Nothing changed.
  EXPECT_EQ(scheduler.status(id).priority(), 1u);
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_QUEUED);
}

TEST_F(JobControl, PriorityChangesTheOrderOfLeases) {
  // Equal weights share the leases evenly (earlier job first on ties)...
  const std::string a = scheduler.submit(testing::smallJob(1));
  const std::string b = scheduler.submit(testing::smallJob(1));
  std::string order;
  for (int i = 0; i < 8; ++i) order += scheduler.lease("w")->task.jobId == a ? 'a' : 'b';
  EXPECT_EQ(order, "abababab");
  // ...and once b weighs 3, b gets three leases for each of a's.
  Scheduler fresh{clock, nullptr, controlOptions()};
  const std::string x = fresh.submit(testing::smallJob(1));
  const std::string y = fresh.submit(testing::smallJob(1));
  EXPECT_EQ(fresh.setPriority(y, 3).priority(), 3u);
  order.clear();
  for (int i = 0; i < 8; ++i) order += fresh.lease("w")->task.jobId == x ? 'x' : 'y';
  EXPECT_EQ(order, "xyyyxyyy");
  // Lowering it back mid-run: y's leases so far were charged at weight 3, so they are even, and
  // alternate from here (ties go to the earlier job).
  fresh.setPriority(y, 1);
  order.clear();
  for (int i = 0; i < 8; ++i) order += fresh.lease("w")->task.jobId == x ? 'x' : 'y';
  EXPECT_EQ(order, "xyxyxyxy");
}

TEST_F(JobControl, TaskHistoryKeepsEveryAttemptWithItsError) {
  const std::string id = scheduler.submit(testing::smallJob(1));
  auto first = scheduler.lease("w1");
  ASSERT_TRUE(first);
  EXPECT_TRUE(scheduler.fail(first->lease.id, "out of memory"));
  clock.advanceMs(1000);
  auto second = scheduler.lease("w2");
  ASSERT_TRUE(second);
  ASSERT_EQ(second->task.id, first->task.id) << "the retry goes first";
  scheduler.complete(second->lease.id);
  const std::vector<TaskView> tasks = scheduler.tasksOf(id, std::nullopt);
  ASSERT_EQ(tasks.size(), 13u);
  const TaskView& view = tasks.front();
  EXPECT_EQ(view.task.state, TaskState::Done);
  EXPECT_EQ(view.task.attempts, 1);
  EXPECT_EQ(view.task.lastError, "out of memory");
  ASSERT_EQ(view.history.size(), 2u);
  EXPECT_EQ(view.history[0].workerId, "w1");
  EXPECT_EQ(view.history[0].outcome, "failed");
  EXPECT_EQ(view.history[0].error, "out of memory");
  EXPECT_EQ(view.history[1].workerId, "w2");
  EXPECT_EQ(view.history[1].outcome, "done");
  EXPECT_EQ(view.history[1].endedMs - view.history[1].startedMs, 0);
  EXPECT_EQ(tasks.back().task.kind, TaskKind::Assembly);
  // Who holds what, and who delivered what.
  auto held = scheduler.lease("w1");
  ASSERT_TRUE(held);
  const auto activity = scheduler.workerActivity();
  EXPECT_EQ(activity.at("w2").tilesDone, 1u);
  EXPECT_TRUE(activity.at("w2").leased.empty());
  ASSERT_EQ(activity.at("w1").leased.size(), 1u);
  EXPECT_EQ(activity.at("w1").leased[0].task.id, held->task.id);
  EXPECT_EQ(activity.at("w1").tilesDone, 0u);
}

}  // namespace
}  // namespace tessera::scheduler
