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

}  // namespace
}  // namespace tessera::node
