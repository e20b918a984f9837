// The farm simulation's short mode (see tests/bench/farm_sim.h): a farm with failing and
// vanishing workers and jobs of several priorities runs to the end against the real scheduler;
// every tile is accepted exactly once, nothing accepted is lost (also after reopening the SQLite
// store), healthy workers never lose a result, and jobs share the farm by priority.
#include "tests/bench/farm_sim.h"

#include <gtest/gtest.h>
#include <unistd.h>

namespace tessera::farmsim {
namespace {

SimConfig shortConfig(bool sqlite, const std::filesystem::path& database) {
  SimConfig config;
  config.workers = 120;
  config.failingFraction = 0.04;
  config.vanishingFraction = 0.04;
  config.sqlite = sqlite;
  config.databasePath = database;
  config.seed = 7;
  config.settleMs = 20'000;
  config.jobs = {
      {"main", 0, 24, 640, 384, 64, 1},  // 60 tiles a frame
      {"urgent", 20'000, 12, 640, 384, 64, 3},
      {"other", 30'000, 12, 640, 384, 64, 1},
  };
  return config;
}

void expectInvariants(const SimResult& r) {
  ASSERT_TRUE(r.finished);
  EXPECT_TRUE(r.allJobsDone);
  EXPECT_EQ(r.tileTasks, 24u * 60 + 12 * 60 + 12 * 60);
  // Every tile task accepted exactly once, and still Done at the end.
  EXPECT_EQ(r.acceptedTiles, r.tileTasks);
  EXPECT_EQ(r.acceptedCount.size(), r.tileTasks);
  EXPECT_EQ(r.duplicateAccepts, 0u);
  EXPECT_TRUE(r.tilesNotDone.empty());
  // Faults happened, and only they cost work: no healthy worker's result was refused.
  EXPECT_GT(r.failedTasks, 0u);
  EXPECT_GT(r.leaseExpiries, 0u);
  EXPECT_EQ(r.refusedHealthyUploads, 0u);
  EXPECT_GT(r.lostWorkS - r.supersededWorkS, 0.0);
  EXPECT_LT(r.lostWorkS - r.supersededWorkS, 0.05 * r.farmBusyS);
  // Backup copies run only when nothing else is ready: a bounded share of the farm.
  EXPECT_LT(r.supersededWorkS, 0.10 * r.farmBusyS);
  // The makespan is at least the ideal (the ideal is a lower bound).
  EXPECT_GE(r.makespanS, r.idealS);
  // Jobs with a backlog hold the farm in proportion to their priority.
  int judged = 0;
  for (const auto& job : r.jobs) {
    if (job.contendedSamples == 0) continue;
    ++judged;
    EXPECT_GT(job.fairShareRatio, 0.8) << job.name;
    EXPECT_LT(job.fairShareRatio, 1.25) << job.name;
  }
  EXPECT_GE(judged, 2);
}

TEST(FarmSimulation, NullStoreKeepsEveryInvariant) {
  expectInvariants(FarmSimulation(shortConfig(false, {})).run());
}

TEST(FarmSimulation, SqliteStoreKeepsEveryInvariantAndEveryAcceptedTileOnDisk) {
  const auto directory = std::filesystem::temp_directory_path() /
                         ("tessera-farm-sim-test-" + std::to_string(getpid()));
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  const SimResult r = FarmSimulation(shortConfig(true, directory / "jobs.db")).run();
  expectInvariants(r);
  EXPECT_GT(r.storeRows, r.tileTasks);
  // A master restarted on the store finds every accepted tile done.
  scheduler::SqliteJobStore reopened(directory / "jobs.db");
  const auto stored = reopened.load();
  size_t tilesDone = 0;
  for (const auto& task : stored.tasks)
    if (task.kind == scheduler::TaskKind::Tile) {
      EXPECT_EQ(task.state, scheduler::TaskState::Done) << task.id;
      ++tilesDone;
    }
  EXPECT_EQ(tilesDone, r.tileTasks);
  for (const auto& job : stored.jobs) EXPECT_EQ(job.state, v1::JOB_DONE) << job.id;
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace tessera::farmsim
