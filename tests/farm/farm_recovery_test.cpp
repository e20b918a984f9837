// The master's own faults over real gRPC: a full spool disk, tiles lost from the spool, an
// assembly that cannot write, a job retried after it failed. No tile acknowledged is lost, and
// no job fails for good that the farm can finish once the fault is gone.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "../support/run_command.h"
#include "farm_fixture.h"
#include "node/common/call_auth.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/exr_memory.h"
#include "scheduler/manual_clock.h"

namespace tessera::node {
namespace {

using testing::FarmHarness;
using testing::PatternBackend;

void expectPatternFrame(const std::filesystem::path& file, int frame) {
  const ExrImage image = readExrFile(file);
  ASSERT_EQ(image.image.width, 100);
  ASSERT_EQ(image.image.height, 70);
  for (int y = 0; y < 70; ++y)
    for (int x = 0; x < 100; ++x)
      for (size_t c = 0; c < 4; ++c)
        ASSERT_EQ(image.image.at(x, y, c), testing::patternValue(frame, x, y, c))
            << file << " pixel " << x << "," << y;
}

std::string patternTileBytes(const scheduler::Task& task) {
  ImageBuffer tile(task.width(), task.height(), {"R", "G", "B", "A"});
  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x)
      for (size_t c = 0; c < 4; ++c)
        tile.at(x, y, c) = testing::patternValue(task.frame, task.x0 + x, task.y0 + y, c);
  return encodeExr(tile, {task.x0, task.y0}).bytes;
}

// Waits (bounded) for `condition`, which the master makes true in the background.
bool eventually(const std::function<bool()>& condition) {
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > giveUp) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// Every file under `directory` (none may be temporary or partial once a job has ended). The
// master may be deleting files meanwhile, so nothing here touches a listed path again.
std::vector<std::string> filesUnder(const std::filesystem::path& directory) {
  std::vector<std::string> names;
  std::error_code error;
  for (auto it = std::filesystem::recursive_directory_iterator(directory, error);
       !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error))
    if (it->is_regular_file(error))
      names.push_back(it->path().lexically_relative(directory).string());
  std::sort(names.begin(), names.end());
  return names;
}

// The spool's disk is full for the first `failures` writes.
class FullForAWhile final : public scheduler::FileOps {
 public:
  explicit FullForAWhile(int failures) : left_(failures) {}
  ssize_t write(int fd, const void* data, size_t size) const override {
    if (left_.fetch_sub(1) > 0) {
      errno = ENOSPC;
      return -1;
    }
    return ::write(fd, data, size);
  }
  mutable std::atomic<int> left_;
};

TEST(FarmRecovery, AFullSpoolDiskDelaysTilesButLosesNoneAndFailsNoJob) {
  FarmHarness farm;
  farm.options.spoolFileOps = std::make_shared<FullForAWhile>(10);
  farm.startMaster();
  auto backend = std::make_shared<PatternBackend>();
  farm.startWorkers(2, backend);
  const std::string id = farm.client().submit(testing::smallJob("full/shot.####.exr", 2));
  const v1::JobStatus done = farm.waitForJob(id);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  for (int frame = 1; frame <= 2; ++frame)
    expectPatternFrame(farm.options.outputRoot / fmt::format("full/shot.{:04}.exr", frame), frame);
  uint64_t retries = 0;
  for (const auto& worker : farm.workers) retries += worker->counters().uploadRetries;
  EXPECT_GE(retries, 1u);
  // The tiles were sent again, not rendered again.
  EXPECT_EQ(backend->renders.load(), 24);
  EXPECT_TRUE(eventually([&] { return filesUnder(farm.options.dataDirectory / "spool").empty(); }))
      << fmt::format("{}", fmt::join(filesUnder(farm.options.dataDirectory / "spool"), ", "));
  EXPECT_EQ(filesUnder(farm.options.outputRoot),
            (std::vector<std::string>{"full/shot.0001.exr", "full/shot.0002.exr"}));
}

// A tmpfs of `size` mounted at `directory` for the test's duration (root only).
class SmallDisk {
 public:
  SmallDisk(const std::filesystem::path& directory, const char* size) : directory_(directory) {
    std::filesystem::create_directories(directory);
    mounted_ = ::mount("tessera-test", directory.c_str(), "tmpfs", 0,
                       fmt::format("size={}", size).c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(directory_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  void fill() {
    std::ofstream filler(directory_ / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (filler.write(block.data(), block.size())) {
    }
  }
  void free() { std::filesystem::remove(directory_ / "filler"); }

 private:
  std::filesystem::path directory_;
  bool mounted_ = false;
};

TEST(FarmRecovery, AFullOutputDiskMakesAssemblyWaitAndTheJobFinishesWhenSpaceReturns) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  FarmHarness farm;
  farm.options.scheduling.backoffBaseMs = 50;
  farm.options.scheduling.backoffMaxMs = 400;
  farm.options.scheduling.maxAssemblyAttempts = 1000;  // bounded by the test, not the count
  SmallDisk disk(farm.options.outputRoot, "2m");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs: " << std::strerror(errno);
  disk.fill();
  farm.startMaster();
  auto backend = std::make_shared<PatternBackend>();
  farm.startWorkers(2, backend);
  auto client = farm.client();
  const std::string id = client.submit(testing::smallJob("shot.####.exr", 2));
  // Every tile arrives, but no frame can be written.
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (client.status(id).tiles_done() < 24 && std::chrono::steady_clock::now() < giveUp)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::seconds(1));  // several assembly attempts fail
  const v1::JobStatus waiting = client.status(id);
  EXPECT_EQ(waiting.state(), v1::JOB_RUNNING) << waiting.error();
  EXPECT_EQ(waiting.frames_done(), 0u);
  disk.free();
  const v1::JobStatus done = farm.waitForJob(id);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  for (int frame = 1; frame <= 2; ++frame)
    expectPatternFrame(farm.options.outputRoot / fmt::format("shot.{:04}.exr", frame), frame);
  EXPECT_EQ(filesUnder(farm.options.outputRoot),
            (std::vector<std::string>{"shot.0001.exr", "shot.0002.exr"}));
}

TEST(FarmRecovery, ATileLostFromTheSpoolIsRenderedAgainAtAssembly) {
  FarmHarness farm;
  farm.options.dataDirectory = farm.root / "core-data";
  scheduler::ManualClock clock;
  MasterCore core(farm.options, clock);
  const std::string id = core.submit(testing::smallJob("lost.exr"));
  std::vector<scheduler::Task> tiles;
  while (auto grant = core.scheduler().lease("w1")) {
    core.intake().accept(grant->lease.id, patternTileBytes(grant->task));
    tiles.push_back(grant->task);
  }
  ASSERT_EQ(tiles.size(), 12u);
  const auto spool = farm.options.dataDirectory / "spool" / id;
  std::filesystem::remove(spool / fmt::format("{}.exr", tiles[4].id));
  std::filesystem::resize_file(spool / fmt::format("{}.exr", tiles[9].id), 10);
  ASSERT_TRUE(core.assembleNextFrame());
  v1::JobStatus status = core.scheduler().status(id);
  EXPECT_EQ(status.state(), v1::JOB_RUNNING) << status.error();
  EXPECT_EQ(status.tiles_done(), 10u);
  EXPECT_FALSE(std::filesystem::exists(farm.options.outputRoot / "lost.exr"));
  std::vector<scheduler::TaskId> again;
  while (auto grant = core.scheduler().lease("w2")) {
    again.push_back(grant->task.id);
    core.intake().accept(grant->lease.id, patternTileBytes(grant->task));
  }
  std::sort(again.begin(), again.end());
  EXPECT_EQ(again, (std::vector<scheduler::TaskId>{tiles[4].id, tiles[9].id}));
  ASSERT_TRUE(core.assembleNextFrame());
  EXPECT_EQ(core.scheduler().status(id).state(), v1::JOB_DONE);
  expectPatternFrame(farm.options.outputRoot / "lost.exr", 1);
}

// Fails every tile of frame 2 until told otherwise.
class FailingFrameBackend final : public TileBackend {
 public:
  ImageBuffer render(const std::string& hash, const v1::Scene& scene,
                     const std::filesystem::path& root, int frame, PixelRect rect,
                     const std::atomic<bool>& cancel, RenderStats& stats) override {
    if (frame == 2 && failing) throw std::runtime_error("renderer out of memory");
    return pattern.render(hash, scene, root, frame, rect, cancel, stats);
  }
  std::atomic<bool> failing{true};
  PatternBackend pattern;
};

TEST(FarmRecovery, AFailedJobIsRetriedWithTheRetryVerbAndFinishesIdentically) {
  FarmHarness farm;
  farm.startMaster();
  auto backend = std::make_shared<FailingFrameBackend>();
  farm.startWorkers(2, backend);
  v1::JobSpec spec = testing::smallJob("again/shot.####.exr", 3);
  spec.set_max_attempts(2);
  auto client = farm.client();
  const std::string id = client.submit(spec);
  const v1::JobStatus failed = farm.waitForJob(id);
  ASSERT_EQ(failed.state(), v1::JOB_FAILED);
  EXPECT_NE(failed.error().find("out of memory"), std::string::npos) << failed.error();
  // A failed job's spool is removed; its frames already in place stay.
  EXPECT_TRUE(eventually(
      [&] { return !std::filesystem::exists(farm.options.dataDirectory / "spool" / id); }));

  backend->failing = false;
  const auto retried = tessera::testing::runTessera(fmt::format(
      "retry {} --master {} --token {} --watch", id, farm.address(), farm.options.clientToken));
  EXPECT_EQ(retried.exitCode, 0) << retried.output;
  EXPECT_NE(retried.output.find("DONE"), std::string::npos) << retried.output;
  const v1::JobStatus done = client.status(id);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  for (int frame = 1; frame <= 3; ++frame)
    expectPatternFrame(farm.options.outputRoot / fmt::format("again/shot.{:04}.exr", frame), frame);
  try {
    client.retry(id);
    ADD_FAILURE() << "retried a finished job";
  } catch (const FarmCallError& error) {
    EXPECT_EQ(error.code, grpc::StatusCode::FAILED_PRECONDITION) << error.what();
  }
}

TEST(FarmRecovery, ACancelledJobLeavesNoSpool) {
  FarmHarness farm;
  farm.startMaster();
  auto backend = std::make_shared<PatternBackend>();
  auto client = farm.client();
  const std::string id = client.submit(testing::smallJob("c/shot.####.exr", 3));
  farm.startWorkers(1, backend);
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (client.status(id).tiles_done() < 3 && std::chrono::steady_clock::now() < giveUp)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  client.cancel(id);
  farm.stopWorkers();
  EXPECT_EQ(client.status(id).state(), v1::JOB_CANCELLED);
  // An upload refused by the cancel may have made the job's spool directory meanwhile; the
  // housekeeper removes it within a second.
  EXPECT_TRUE(eventually(
      [&] { return !std::filesystem::exists(farm.options.dataDirectory / "spool" / id); }));
}

}  // namespace
}  // namespace tessera::node
