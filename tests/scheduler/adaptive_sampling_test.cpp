// Farm-level adaptive sampling in the scheduler: a tile whose uploaded estimate is above the
// job's target gets a further sample pass in the same commit as its result, the frame waits for
// it, the graph a job ends with does not depend on the workers or the arrival order, and pass
// tasks survive a master restart.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <tuple>

#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "scheduler/sqlite_job_store.h"
#include "scratch_store_test.h"
#include "test_job.h"

namespace tessera::scheduler {
namespace {

// 4 x 3 tiles of 4 samples, target 0.01, at most 64 samples.
JobRecord adaptiveJob(int frames = 1) {
  JobRecord job = testing::smallJob(frames);
  job.spec.mutable_adaptive()->set_target_error(0.01);
  job.spec.mutable_adaptive()->set_max_samples_per_pixel(64);
  return job;
}

// The estimate a tile's pass reports: tiles of the first column are noisy (0.16 after 4
// samples, falling as 1 / samples), the rest are clean.
double estimateFor(const Task& task) {
  const double n = task.sampleEnd - task.sampleStart;
  return task.x0 == 0 ? 0.16 * 4 / n : 0.001;
}

using TileRange = std::tuple<int, int, int, uint32_t, uint32_t>;  // frame, x0, y0, samples

// Runs the job with `workers` workers holding up to one lease each, completing the held leases
// in an order drawn from `seed`; returns every tile task's range and then finishes the frames.
std::vector<TileRange> runJob(Scheduler& scheduler, const std::string& id, int workers,
                              unsigned seed) {
  std::mt19937 random(seed);
  std::vector<TileRange> ranges;
  for (;;) {
    std::vector<LeaseGrant> held;
    for (int w = 0; w < workers; ++w)
      if (auto grant = scheduler.lease(fmt::format("w{}", w))) held.push_back(*grant);
    if (held.empty()) break;
    std::shuffle(held.begin(), held.end(), random);
    for (const LeaseGrant& grant : held) {
      scheduler.complete(grant.lease.id, {}, estimateFor(grant.task));
      ranges.emplace_back(grant.task.frame, grant.task.x0, grant.task.y0, grant.task.sampleStart,
                          grant.task.sampleEnd);
    }
  }
  while (auto assembly = scheduler.takeAssembly()) scheduler.finishAssembly(assembly->id, "f");
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_DONE);
  std::sort(ranges.begin(), ranges.end());
  return ranges;
}

TEST(AdaptiveSampling, NoisyTilesGetPassesThatContinueTheirSamplesUntilTheTargetIsMet) {
  ManualClock clock;
  Scheduler scheduler(clock, nullptr);
  const std::string id = scheduler.submit(adaptiveJob());
  const auto ranges = runJob(scheduler, id, 1, 1);
  // The three tiles of the first column: 4 samples at 0.16 predicts 64 (16x), so passes go to 16
  // (4x at most per pass: 0.04) and then 64 (0.01, the target): [4, 16) and [16, 64).
  std::map<std::pair<int, int>, std::vector<std::pair<uint32_t, uint32_t>>> passes;
  for (const auto& [frame, x0, y0, start, end] : ranges) passes[{x0, y0}].push_back({start, end});
  ASSERT_EQ(passes.size(), 12u);
  for (const auto& [tile, list] : passes) {
    if (tile.first == 0)
      EXPECT_EQ(list, (std::vector<std::pair<uint32_t, uint32_t>>{{0, 4}, {4, 16}, {16, 64}}));
    else
      EXPECT_EQ(list, (std::vector<std::pair<uint32_t, uint32_t>>{{0, 4}}));
  }
  const v1::JobStatus status = scheduler.status(id);
  EXPECT_EQ(status.sample_passes(), 6u);
  EXPECT_EQ(status.sample_passes_done(), 6u);
  EXPECT_EQ(status.tiles_total(), 18u);
  EXPECT_EQ(status.tiles_done(), 18u);
}

TEST(AdaptiveSampling, FrameIsAssembledOnlyAfterEveryPassOfItsTiles) {
  ManualClock clock;
  Scheduler scheduler(clock, nullptr);
  const std::string id = scheduler.submit(adaptiveJob());
  std::vector<LeaseGrant> passes;
  while (auto grant = scheduler.lease("w1")) {
    if (grant->task.sampleStart > 0) {
      passes.push_back(*grant);  // held: not rendered yet
      continue;
    }
    scheduler.complete(grant->lease.id, {}, estimateFor(grant->task));
  }
  ASSERT_EQ(passes.size(), 3u);
  EXPECT_FALSE(scheduler.takeAssembly());  // every first pass is in, the passes are not
  // 16 x 16 x 0.16 / 16^2: the combined estimate meets the target, so no further pass.
  for (const auto& pass : passes) scheduler.complete(pass.lease.id, {}, 0.0);
  EXPECT_EQ(scheduler.status(id).sample_passes(), 3u);
  EXPECT_TRUE(scheduler.takeAssembly());
}

TEST(AdaptiveSampling, PassesDoNotDependOnWorkerCountOrArrivalOrder) {
  std::vector<TileRange> first;
  for (int workers : {1, 3, 7})
    for (unsigned seed : {1u, 2u, 3u}) {
      ManualClock clock;
      Scheduler scheduler(clock, nullptr);
      const std::string id = scheduler.submit(adaptiveJob(2));
      const auto ranges = runJob(scheduler, id, workers, seed);
      if (first.empty())
        first = ranges;
      else
        EXPECT_EQ(ranges, first) << workers << " workers, order " << seed;
    }
  EXPECT_EQ(first.size(), 2u * 18u);
}

TEST(AdaptiveSampling, WithoutTheSpecOrAnEstimateNoPassIsAdded) {
  ManualClock clock;
  Scheduler scheduler(clock, nullptr);
  const std::string plain = scheduler.submit(testing::smallJob());
  while (auto grant = scheduler.lease("w1")) scheduler.complete(grant->lease.id, {}, 5.0);
  EXPECT_EQ(scheduler.status(plain).sample_passes(), 0u);
  EXPECT_EQ(scheduler.status(plain).tiles_total(), 12u);
}

class AdaptiveRestart : public ScratchStoreTest {};

TEST_F(AdaptiveRestart, PassTasksAndTheirEstimatesSurviveARestart) {
  std::string id;
  {
    SqliteJobStore store(database());
    Scheduler before(clock, &store);
    id = before.submit(adaptiveJob());
    // Every first pass is accepted; the master dies before any further pass is rendered
    // (the passes, first in the queue, are leased by a worker that dies with it).
    int firstPasses = 0;
    while (firstPasses < 12) {
      auto grant = before.lease("w1");
      ASSERT_TRUE(grant);
      if (grant->task.sampleStart > 0) continue;
      before.complete(grant->lease.id, {}, estimateFor(grant->task));
      ++firstPasses;
    }
    EXPECT_EQ(before.status(id).sample_passes(), 3u);
  }
  SqliteJobStore store(database());
  Scheduler after(clock, &store);
  after.restore();
  v1::JobStatus status = after.status(id);
  EXPECT_EQ(status.sample_passes(), 3u);
  EXPECT_EQ(status.sample_passes_done(), 0u);
  EXPECT_EQ(status.tiles_total(), 15u);
  EXPECT_EQ(status.tiles_done(), 12u);
  EXPECT_FALSE(after.takeAssembly());  // the frame still waits for its passes
  // The passes are leasable at once, with their ranges; their results decide the next passes
  // from the estimates stored before the restart.
  // The dead worker's leases on them were kept by the orderly stop; they expire first.
  clock.advanceMs(15001);
  int passes = 0;
  while (auto grant = after.lease("w2")) {
    EXPECT_EQ(grant->task.x0, 0);
    EXPECT_GT(grant->task.sampleStart, 0u);
    after.complete(grant->lease.id, {}, estimateFor(grant->task));
    ++passes;
  }
  EXPECT_EQ(passes, 6);  // [4, 16) then [16, 64) for each of the three tiles
  auto assembly = after.takeAssembly();
  ASSERT_TRUE(assembly);
  EXPECT_EQ(after.tilesOfFrame(id, 1).size(), 18u);
  after.finishAssembly(assembly->id, "out/shot.0001.exr");
  EXPECT_EQ(after.status(id).state(), v1::JOB_DONE);
}

}  // namespace
}  // namespace tessera::scheduler
