// MasterCore on its own: no gRPC, no threads, time moved by a ManualClock. The services are thin
// adapters over this interface (submit, registerWorker, assignment, intake, assembleNextFrame),
// so the master's behaviour is pinned here: what a lease hands out, that an expired lease's
// result is refused, that every tile lands exactly once in the assembled frame, and that a
// restarted master resumes where it stopped.
#include "node/master/master_core.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "farm_fixture.h"
#include "node/common/invalid_job.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/exr_memory.h"
#include "scheduler/manual_clock.h"
#include "scheduler/output_pattern.h"

namespace tessera::node {
namespace {

namespace fs = std::filesystem;

// A tile whose pixel values are a pure function of (frame, x, y, channel), so the assembled frame
// proves where every tile went.
float tileValue(int frame, int x, int y, size_t channel) {
  return static_cast<float>((frame * 7 + x * 3 + y * 5 + static_cast<int>(channel)) % 64) / 64.0f;
}

std::string tileBytes(const v1::TaskAssignment& task, const std::vector<std::string>& channels) {
  ImageBuffer image(task.x1() - task.x0(), task.y1() - task.y0(), channels);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (size_t c = 0; c < image.channelCount(); ++c)
        image.at(x, y, c) = tileValue(task.frame(), task.x0() + x, task.y0() + y, c);
  return encodeExr(image, {task.x0(), task.y0()}).bytes;
}

class MasterCoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::scratch("core");
    options_.dataDirectory = root_ / "data";
    options_.outputRoot = root_ / "out";
    options_.assetRoot = root_ / "assets";
    fs::create_directories(options_.assetRoot);
    options_.scheduling.leaseDurationMs = 10'000;
  }
  void TearDown() override { fs::remove_all(root_); }

  fs::path root_;
  MasterOptions options_;
  scheduler::ManualClock clock_;
};

TEST_F(MasterCoreTest, RefusesABadSpecNamingTheFieldAndStoresNothing) {
  MasterCore core(options_, clock_);
  v1::JobSpec spec = testing::smallJob("bad.exr");
  spec.mutable_scene()->mutable_camera()->set_width(20000);
  try {
    core.submit(spec);
    FAIL() << "a camera wider than the limit was accepted";
  } catch (const InvalidJob& error) {
    EXPECT_EQ(error.field, "spec.scene.camera.width");
  }
  EXPECT_TRUE(core.scheduler().list(true).empty());
}

TEST_F(MasterCoreTest, LeasesCarryTheTaskAndItsSceneAndEveryTileLandsOnce) {
  MasterCore core(options_, clock_);
  const std::string jobId = core.submit(testing::smallJob("frame.####.exr", 2));
  const auto channels = core.scheduler().job(jobId).channels;
  const std::string worker = core.registerWorker(v1::RegisterWorkerRequest{});
  ASSERT_FALSE(worker.empty());

  std::set<std::tuple<int, int, int>> seen;
  while (auto grant = core.scheduler().lease(worker)) {
    const v1::TaskAssignment task = core.assignment(*grant);
    EXPECT_EQ(task.job_id(), jobId);
    EXPECT_EQ(task.lease_id(), grant->lease.id);
    EXPECT_TRUE(core.blobs().read(task.scene_hash())) << "the scene must be fetchable";
    EXPECT_GT(task.deadline_unix_ms(), 0);
    EXPECT_TRUE(seen.insert({task.frame(), task.x0(), task.y0()}).second) << "leased twice";
    core.intake().accept(task.lease_id(), tileBytes(task, channels));
  }
  const v1::Scene scene = testing::smallScene();
  const auto& camera = scene.camera();
  const int tileSize = static_cast<int>(scene.render().tile_size());
  const int tilesPerFrame = static_cast<int>(((camera.width() + tileSize - 1) / tileSize) *
                                             ((camera.height() + tileSize - 1) / tileSize));
  EXPECT_EQ(seen.size(), static_cast<size_t>(2 * tilesPerFrame));

  int assembled = 0;
  while (core.assembleNextFrame()) ++assembled;
  EXPECT_EQ(assembled, 2);
  EXPECT_EQ(core.scheduler().status(jobId).state(), v1::JOB_DONE);
  for (int frame = 1; frame <= 2; ++frame) {
    const auto file =
        readExrFile(options_.outputRoot / scheduler::framePath("frame.####.exr", frame, true));
    ASSERT_EQ(file.image.width, static_cast<int>(camera.width()));
    for (int y = 0; y < file.image.height; ++y)
      for (int x = 0; x < file.image.width; ++x)
        for (size_t c = 0; c < file.image.channelCount(); ++c)
          ASSERT_EQ(file.image.at(x, y, c), tileValue(frame, x, y, c))
              << "frame " << frame << " pixel " << x << "," << y;
  }
}

TEST_F(MasterCoreTest, AnExpiredLeaseIsReLeasedAndItsLateResultRefused) {
  MasterCore core(options_, clock_);
  const std::string jobId = core.submit(testing::smallJob("late.exr"));
  const auto channels = core.scheduler().job(jobId).channels;
  const std::string slow = core.registerWorker(v1::RegisterWorkerRequest{});
  const std::string fast = core.registerWorker(v1::RegisterWorkerRequest{});
  auto first = core.scheduler().lease(slow);
  ASSERT_TRUE(first);
  const v1::TaskAssignment stale = core.assignment(*first);

  clock_.advanceMs(options_.scheduling.leaseDurationMs + 1);
  core.scheduler().expireLeases();
  bool reLeased = false;
  while (auto grant = core.scheduler().lease(fast)) {
    const v1::TaskAssignment task = core.assignment(*grant);
    reLeased |= task.task_id() == stale.task_id();
    core.intake().accept(task.lease_id(), tileBytes(task, channels));
  }
  EXPECT_TRUE(reLeased) << "the expired task must go to another worker";
  EXPECT_THROW(core.intake().accept(stale.lease_id(), tileBytes(stale, channels)),
               scheduler::LeaseRefused);
  EXPECT_TRUE(core.assembleNextFrame());
  EXPECT_EQ(core.scheduler().status(jobId).state(), v1::JOB_DONE);
}

TEST_F(MasterCoreTest, ARestartedMasterResumesWithoutLeasingDoneTilesAgain) {
  std::string jobId;
  std::set<uint64_t> done;
  std::vector<std::string> channels;
  {
    MasterCore core(options_, clock_);
    jobId = core.submit(testing::smallJob("resume.exr"));
    channels = core.scheduler().job(jobId).channels;
    const std::string worker = core.registerWorker(v1::RegisterWorkerRequest{});
    for (int i = 0; i < 3; ++i) {
      auto grant = core.scheduler().lease(worker);
      ASSERT_TRUE(grant);
      const v1::TaskAssignment task = core.assignment(*grant);
      core.intake().accept(task.lease_id(), tileBytes(task, channels));
      done.insert(task.task_id());
    }
  }  // the master stops; its SQLite store and spool stay
  MasterCore core(options_, clock_);
  const std::string worker = core.registerWorker(v1::RegisterWorkerRequest{});
  while (auto grant = core.scheduler().lease(worker)) {
    const v1::TaskAssignment task = core.assignment(*grant);
    EXPECT_EQ(done.count(task.task_id()), 0u) << "a finished tile was leased again";
    EXPECT_FALSE(task.scene_hash().empty());
    core.intake().accept(task.lease_id(), tileBytes(task, channels));
  }
  EXPECT_TRUE(core.assembleNextFrame());
  EXPECT_EQ(core.scheduler().status(jobId).state(), v1::JOB_DONE);
}

// Adaptive sampling through the master: passes are handed out with their sample range and float
// pixels, a pass without its statistics or of another range is refused, a pass added before a
// restart is leased after it, and the frame holds each tile's passes merged by sample count.
TEST_F(MasterCoreTest, SamplePassesAreCheckedSurviveARestartAndAreMergedBySampleCount) {
  v1::JobSpec spec = testing::smallJob("adaptive.exr");
  spec.set_samples_per_pixel(4);
  spec.mutable_scene()->mutable_render()->mutable_output()->set_pixel_type(v1::PIXEL_FLOAT);
  spec.mutable_adaptive()->set_target_error(0.01);
  spec.mutable_adaptive()->set_max_samples_per_pixel(16);
  // A pass's pixels: the tile pattern plus its first sample index, so the merge is visible.
  auto passBytes = [](const v1::TaskAssignment& task, const std::vector<std::string>& channels) {
    ImageBuffer image(task.x1() - task.x0(), task.y1() - task.y0(), channels);
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        for (size_t c = 0; c < image.channelCount(); ++c)
          image.at(x, y, c) =
              tileValue(task.frame(), task.x0() + x, task.y0() + y, c) + task.sample_start();
    ExrWriteOptions options;
    options.pixelType = ExrPixelType::Float;
    return encodeExr(image, {task.x0(), task.y0()}, options).bytes;
  };
  auto statistics = [](const v1::TaskAssignment& task, double error) {
    v1::TileStatistics s;
    s.set_relative_error(error);
    s.set_sample_start(task.sample_start());
    s.set_sample_end(task.sample_end());
    s.set_samples(uint64_t(task.x1() - task.x0()) * (task.y1() - task.y0()) *
                  (task.sample_end() - task.sample_start()));
    return s;
  };
  std::string jobId;
  std::vector<std::string> channels;
  {
    MasterCore core(options_, clock_);
    jobId = core.submit(spec);
    channels = core.scheduler().job(jobId).channels;
    const std::string worker = core.registerWorker(v1::RegisterWorkerRequest{});
    int refused = 0;
    while (auto grant = core.scheduler().lease(worker)) {
      const v1::TaskAssignment task = core.assignment(*grant);
      EXPECT_EQ(task.pixel_type(), v1::PIXEL_FLOAT);
      if (task.sample_start() > 0) continue;  // a pass; its worker dies with the master
      EXPECT_EQ(task.sample_end(), 4u);
      if (task.x0() != 0 && refused == 0) {
        // Refused, and requeued after a backoff: no statistics...
        EXPECT_THROW(core.intake().accept(task.lease_id(), passBytes(task, channels)),
                     scheduler::TileRejected);
        ++refused;
        continue;
      }
      if (task.x0() != 0 && refused == 1) {
        // ...and statistics of another range than the task's.
        v1::TileStatistics wrong = statistics(task, 0.0);
        wrong.set_sample_end(8);
        EXPECT_THROW(core.intake().accept(task.lease_id(), passBytes(task, channels), &wrong),
                     scheduler::TileRejected);
        ++refused;
        continue;
      }
      // The left column is noisy: 0.04 at 4 spp predicts 16 samples, one pass [4, 16).
      const v1::TileStatistics s = statistics(task, task.x0() == 0 ? 0.04 : 0.001);
      core.intake().accept(task.lease_id(), passBytes(task, channels), &s);
    }
    EXPECT_EQ(refused, 2);
    EXPECT_EQ(core.scheduler().status(jobId).sample_passes(), 3u);
  }  // the master stops with the passes added and not rendered
  MasterCore core(options_, clock_);
  clock_.advanceMs(20'000);  // the passes' leases, kept by the orderly stop, run out
  EXPECT_EQ(core.scheduler().status(jobId).sample_passes(), 3u);
  EXPECT_FALSE(core.assembleNextFrame());
  const std::string worker = core.registerWorker(v1::RegisterWorkerRequest{});
  int passes = 0, firsts = 0;
  while (auto grant = core.scheduler().lease(worker)) {
    const v1::TaskAssignment task = core.assignment(*grant);
    if (task.sample_start() > 0) {
      EXPECT_EQ(task.x0(), 0);
      EXPECT_EQ(task.sample_start(), 4u);
      EXPECT_EQ(task.sample_end(), 16u);
      ++passes;
    } else {
      ++firsts;  // the two refused first passes
    }
    const v1::TileStatistics s =
        statistics(task, task.x0() == 0 && task.sample_start() == 0 ? 0.04 : 0.0);
    core.intake().accept(task.lease_id(), passBytes(task, channels), &s);
  }
  EXPECT_EQ(passes, 3);
  EXPECT_EQ(firsts, 2);
  EXPECT_TRUE(core.assembleNextFrame());
  EXPECT_EQ(core.scheduler().status(jobId).state(), v1::JOB_DONE);
  const ExrImage frame = readExrFile(options_.outputRoot / "adaptive.exr");
  for (int y : {0, 40, 69})
    for (int x : {0, 31, 32, 99}) {
      // Left column: (4 x pattern + 12 x (pattern + 4)) / 16; elsewhere the first pass alone.
      const float pattern = tileValue(1, x, y, 0);
      const float expected = x < 32 ? (4 * pattern + 12 * (pattern + 4)) / 16 : pattern;
      EXPECT_FLOAT_EQ(frame.image.at(x, y, 0), expected) << x << "," << y;
    }
}

}  // namespace
}  // namespace tessera::node
