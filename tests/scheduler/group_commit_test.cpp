// Group commit keeps the promise: a result or submit the master acknowledged survives a SIGKILL
// of the master right after the acknowledgement, and concurrent completions share commits.
// A master child process acknowledges over a pipe; the test kills it mid-stream and reopens the
// store.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <set>
#include <thread>
#include <vector>

#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "scheduler/sqlite_job_store.h"
#include "test_job.h"

namespace tessera::scheduler {
namespace {

class GroupCommitTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory = std::filesystem::temp_directory_path() /
                fmt::format("tessera-group-commit-{}-{}", getpid(),
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(directory);
    std::filesystem::create_directories(directory);
  }
  void TearDown() override { std::filesystem::remove_all(directory); }
  std::filesystem::path database() const { return directory / "jobs.db"; }

  // Runs `master(ackFd)` in a child process, reads 8-byte acknowledgements until `killAfter`
  // arrived, kills the child with SIGKILL and returns every acknowledgement it sent.
  template <typename Master>
  std::vector<uint64_t> killAfterAcks(size_t killAfter, Master master) {
    int fds[2];
    EXPECT_EQ(pipe(fds), 0);
    const pid_t child = fork();
    if (child == 0) {
      close(fds[0]);
      master(fds[1]);
      _exit(0);
    }
    close(fds[1]);
    std::vector<uint64_t> acks;
    uint64_t value = 0;
    bool killed = false;
    while (read(fds[0], &value, sizeof value) == sizeof value) {
      acks.push_back(value);
      if (!killed && acks.size() >= killAfter) {
        kill(child, SIGKILL);
        killed = true;
      }
    }
    close(fds[0]);
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(killed) << "the master ended before " << killAfter << " acknowledgements";
    return acks;
  }

  std::filesystem::path directory;
  ManualClock clock;
};

JobRecord manyTiles() {
  JobRecord job = testing::smallJob(1);
  job.width = 1024;
  job.height = 1024;  // 32 x 32 = 1024 tiles of 32 pixels
  return job;
}

// Killed twice: the second master starts from the WAL the first left (the store holds its lock
// and keeps the WAL index in memory, so each restart rebuilds it from the file) and is killed
// while acknowledging in turn.
TEST_F(GroupCommitTest, EveryAcknowledgedTileSurvivesASigkillOfTheMaster) {
  {
    SqliteJobStore store(database());
    Scheduler scheduler(clock, &store);
    scheduler.submit(manyTiles());
  }
  auto master = [&](int ackFd) {
    SqliteJobStore store(database());
    Scheduler scheduler(clock, &store);
    scheduler.restore();
    // Eight upload handlers completing at once, as the master's gRPC threads do.
    std::vector<std::thread> handlers;
    for (int t = 0; t < 8; ++t)
      handlers.emplace_back([&, t] {
        const std::string worker = fmt::format("w{}", t);
        while (auto grant = scheduler.lease(worker)) {
          scheduler.complete(grant->lease.id);
          const uint64_t id = grant->task.id;
          if (write(ackFd, &id, sizeof id) != sizeof id) return;  // acknowledged
        }
      });
    for (auto& handler : handlers) handler.join();
  };
  std::vector<uint64_t> acks = killAfterAcks(300, master);
  ASSERT_GE(acks.size(), 300u);
  const std::vector<uint64_t> second = killAfterAcks(300, master);
  ASSERT_GE(second.size(), 300u);
  acks.insert(acks.end(), second.begin(), second.end());
  SqliteJobStore reopened(database());
  std::map<TaskId, TaskState> states;
  for (const Task& task : reopened.load().tasks) states[task.id] = task.state;
  for (uint64_t id : acks) EXPECT_EQ(states.at(id), TaskState::Done) << "acked tile " << id;
  EXPECT_EQ(std::set<uint64_t>(acks.begin(), acks.end()).size(), acks.size())
      << "a tile acknowledged before a kill was rendered again after it";
}

TEST_F(GroupCommitTest, EveryAcknowledgedSubmitSurvivesASigkillAndNoJobIdIsReused) {
  const auto acks = killAfterAcks(30, [&](int ackFd) {
    SqliteJobStore store(database());
    Scheduler scheduler(clock, &store);
    for (int i = 0; i < 100000; ++i) {
      const std::string id = scheduler.submit(testing::smallJob());
      const uint64_t seq = std::stoull(id.substr(2));
      if (write(ackFd, &seq, sizeof seq) != sizeof seq) return;
    }
  });
  ASSERT_GE(acks.size(), 30u);
  SqliteJobStore reopened(database());
  Scheduler restarted(clock, &reopened);
  restarted.restore();
  for (uint64_t seq : acks)
    EXPECT_NO_THROW(restarted.status(fmt::format("j-{}", seq))) << "acked job j-" << seq;
  const std::string next = restarted.submit(testing::smallJob());
  const uint64_t nextSeq = std::stoull(next.substr(2));
  for (uint64_t seq : acks) EXPECT_NE(seq, nextSeq) << next << " was handed out before";
}

TEST_F(GroupCommitTest, ConcurrentCompletionsAreAllDurable) {
  SqliteJobStore store(database());
  Scheduler scheduler(clock, &store);
  scheduler.submit(manyTiles());
  const uint64_t commitsBefore = store.commits();
  std::atomic<int> completed{0};
  std::vector<std::thread> handlers;
  for (int t = 0; t < 8; ++t)
    handlers.emplace_back([&, t] {
      const std::string worker = fmt::format("w{}", t);
      while (auto grant = scheduler.lease(worker)) {
        scheduler.complete(grant->lease.id);
        ++completed;
      }
    });
  for (auto& handler : handlers) handler.join();
  EXPECT_EQ(completed.load(), 1024);
  EXPECT_EQ(scheduler.tilesAccepted(), 1024u);
  EXPECT_LE(store.commits() - commitsBefore, 1024u);
  size_t done = 0;
  for (const Task& task : store.load().tasks)
    if (task.kind == TaskKind::Tile && task.state == TaskState::Done) ++done;
  EXPECT_EQ(done, 1024u);
}

// Only a batch that wrote something joins a group: a commit that also answered empty batches
// must not make the next lone result wait for a group that is not coming.
TEST_F(GroupCommitTest, BatchesThatWriteNothingAreNoGroupToWaitFor) {
  SqliteJobStore store(database(), SqliteJobStore::Options{std::chrono::seconds(5)});
  const uint64_t commitsBefore = store.commits();
  for (int i = 0; i < 3; ++i) {
    store.beginBatch();
    store.commitBatch();
  }
  store.updateJobPriority("j-1", 2);
  store.sync();
  EXPECT_EQ(store.commits() - commitsBefore, 1u);
  store.updateJobPriority("j-1", 3);
  store.sync();
  EXPECT_EQ(store.commits() - commitsBefore, 2u);
  EXPECT_EQ(store.gatherWaits(), 0u);
  store.beginBatch();
  store.commitBatch();
  store.sync();
  EXPECT_EQ(store.commits() - commitsBefore, 2u) << "an empty sync committed";
}

}  // namespace
}  // namespace tessera::scheduler
