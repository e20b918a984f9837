// Load test sized for a 2-core CI machine: one master, four 1-thread workers, 10 concurrent jobs
// (single frames and motion-blur sequences) with the real renderer at tiny resolution. With the
// CI environment variable set, sequences are 3 frames; otherwise the 12.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "farm_fixture.h"
#include "render_reference.h"

namespace tessera::node {
namespace {

long residentKilobytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return 0;
}

TEST(FarmLoad, TenConcurrentJobsOnFourWorkersAllCompleteWithEveryTileAssembledOnce) {
  const bool ci = std::getenv("CI") != nullptr;
  const int sequenceFrames = ci ? 3 : 12;
  testing::FarmHarness farm("load");
  farm.startMaster();
  farm.startWorkers(4, nullptr);
  const long residentBefore = residentKilobytes();
  std::vector<std::string> jobs;
  for (int j = 0; j < 10; ++j) {
    v1::JobSpec spec;
    spec.set_name(fmt::format("load-{}", j));
    *spec.mutable_scene() = testing::tinyMotionScene(32, 24, 1);
    const bool sequence = j % 2 == 1;
    spec.set_frame_start(0);
    spec.set_frame_end(sequence ? sequenceFrames - 1 : 0);
    spec.set_output_pattern(fmt::format("job{}/frame.####.exr", j));
    spec.set_priority(1 + j % 3);
    jobs.push_back(farm.client().submit(spec));
  }
  uint64_t tilesTotal = 0;
  for (const auto& id : jobs) {
    const v1::JobStatus done = farm.waitForJob(id);
    ASSERT_EQ(done.state(), v1::JOB_DONE) << id << ": " << done.error();
    EXPECT_EQ(done.tiles_done(), done.tiles_total());
    tilesTotal += done.tiles_total();
  }
  farm.stopWorkers();
  uint64_t accepted = 0;
  for (const auto& worker : farm.workers) accepted += worker->counters().tilesAccepted.load();
  EXPECT_EQ(accepted, tilesTotal) << "a tile was assembled twice or lost";
  EXPECT_EQ(farm.master->core().scheduler().tilesAccepted(), tilesTotal);
  for (int j = 0; j < 10; ++j) {
    const int frames = j % 2 == 1 ? sequenceFrames : 1;
    for (int frame = 0; frame < frames; ++frame)
      EXPECT_TRUE(std::filesystem::exists(farm.options.outputRoot /
                                          fmt::format("job{}/frame.{:04}.exr", j, frame)));
  }
  // Tiles go to the spool on disk, not to the master's memory.
  const long growthKilobytes = residentKilobytes() - residentBefore;
  EXPECT_LT(growthKilobytes, 256 * 1024) << "master memory grew by " << growthKilobytes << " KiB";
  // Finished jobs leave no spooled tiles behind (removed by the housekeeping thread, which
  // shutdown joins).
  farm.master->shutdown();
  for (const auto& id : jobs)
    EXPECT_FALSE(std::filesystem::exists(farm.options.dataDirectory / "spool" / id));
}

}  // namespace
}  // namespace tessera::node
