#include "scheduler/frame_assembler.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <random>

#include "renderer/image_io/exr_file.h"
#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "scheduler/tile_intake.h"
#include "test_job.h"
#include "tile_fixture.h"

namespace tessera::scheduler {
namespace {

std::string fileBytes(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

// Runs a 2-frame job with tiles completed in an order shuffled by `seed`; returns frame bytes.
std::vector<std::string> renderJob(unsigned seed, const std::filesystem::path& root) {
  ManualClock clock;
  Scheduler scheduler(clock, nullptr);
  TileSpool spool(root / "spool");
  TileIntake intake(scheduler, spool);
  FrameAssembler assembler(root / "out", spool);
  JobRecord job = testing::smallJob(2);
  job.spec.set_write_preview(true);
  const std::string id = scheduler.submit(job);
  std::vector<LeaseGrant> grants;
  while (auto grant = scheduler.lease("w")) grants.push_back(*grant);
  std::shuffle(grants.begin(), grants.end(), std::mt19937(seed));
  for (const auto& grant : grants) intake.accept(grant.lease.id, testing::tileBytes(grant.task));
  std::vector<std::string> frames;
  while (auto assembly = scheduler.takeAssembly()) {
    const JobRecord job = scheduler.job(id);
    const std::string output =
        assembler.assemble(job, *assembly, scheduler.tilesOfFrame(id, assembly->frame));
    scheduler.finishAssembly(assembly->id, output);
    frames.push_back(fileBytes(root / "out" / output));
  }
  EXPECT_EQ(scheduler.status(id).state(), v1::JOB_DONE);
  return frames;
}

TEST(FrameAssembler, FrameHoldsEveryTileAtItsPlace) {
  const auto root = testing::scratchDirectory("assemble");
  const auto frames = renderJob(1, root);
  ASSERT_EQ(frames.size(), 2u);
  for (int frame = 1; frame <= 2; ++frame) {
    const ExrImage image = readExrFile(root / "out" / fmt::format("out/shot.{:04}.exr", frame));
    ASSERT_EQ(image.image.width, 100);
    ASSERT_EQ(image.image.height, 70);
    ASSERT_EQ(image.image.channels, (std::vector<std::string>{"R", "G", "B", "A"}));
    for (int y = 0; y < 70; ++y)
      for (int x = 0; x < 100; ++x)
        for (size_t c = 0; c < 4; ++c)
          ASSERT_EQ(image.image.at(x, y, c), testing::expectedValue(frame, x, y, c))
              << "frame " << frame << " pixel " << x << "," << y;
  }
  // A PNG preview of the frame's size stands beside each frame.
  for (int frame = 1; frame <= 2; ++frame) {
    const std::string png = fileBytes(root / "out" / fmt::format("out/shot.{:04}.png", frame));
    ASSERT_GT(png.size(), 24u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    auto bigEndian = [&](size_t at) {
      return (uint8_t(png[at]) << 24) | (uint8_t(png[at + 1]) << 16) | (uint8_t(png[at + 2]) << 8) |
             uint8_t(png[at + 3]);
    };
    EXPECT_EQ(bigEndian(16), 100u);  // IHDR width
    EXPECT_EQ(bigEndian(20), 70u);   // IHDR height
  }
  std::filesystem::remove_all(root);
}

TEST(FrameAssembler, BytesDoNotDependOnArrivalOrder) {
  const auto first = testing::scratchDirectory("order-a");
  const auto second = testing::scratchDirectory("order-b");
  EXPECT_EQ(renderJob(1, first), renderJob(99, second));
  std::filesystem::remove_all(first);
  std::filesystem::remove_all(second);
}

TEST(FrameAssembler, MissingSpooledTileIsAClearErrorAndNothingIsPlaced) {
  const auto root = testing::scratchDirectory("missing");
  ManualClock clock;
  Scheduler scheduler(clock, nullptr);
  TileSpool spool(root / "spool");
  TileIntake intake(scheduler, spool);
  const std::string id = scheduler.submit(testing::smallJob(1));
  while (auto grant = scheduler.lease("w"))
    intake.accept(grant->lease.id, testing::tileBytes(grant->task));
  const auto tiles = scheduler.tilesOfFrame(id, 1);
  std::filesystem::remove(spool.path(id, tiles[5].id));
  auto assembly = scheduler.takeAssembly();
  FrameAssembler assembler(root / "out", spool);
  try {
    assembler.assemble(scheduler.job(id), *assembly, tiles);
    FAIL() << "assembled a frame with a missing tile";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("missing"), std::string::npos) << error.what();
  }
  EXPECT_FALSE(std::filesystem::exists(root / "out/out/shot.0001.exr"));
  std::filesystem::remove_all(root);
}

// A master SIGKILLed while it wrote a frame or its preview left its temporary file; the next
// master assembling that frame removes every kind (the EXR's partial and recompressed files and
// the PNG's), and nothing that only looks like one.
TEST(FrameAssembler, TemporariesOfAKilledMasterAreRemovedWhenTheFrameIsAssembledAgain) {
  const auto root = testing::scratchDirectory("assemble-stale");
  const auto directory = root / "out/out";
  std::filesystem::create_directories(directory);
  const std::vector<std::string> stale = {
      "shot.0001.exr.999999-3.partial.exr", "shot.0001.exr.999999-4.tmp.exr",
      "shot.0001.png.999999-5.tmp.png", "shot.0002.exr.999999-6.tmp"};
  const std::vector<std::string> kept = {"shot.0001.png.notes.tmp.png", "shot.0001.exr.1-2.bak"};
  for (const auto& name : stale) std::ofstream(directory / name) << "left by a killed master";
  for (const auto& name : kept) std::ofstream(directory / name) << "not a temporary";
  renderJob(1, root);
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(directory))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"shot.0001.exr", "shot.0001.exr.1-2.bak",
                                             "shot.0001.png", "shot.0001.png.notes.tmp.png",
                                             "shot.0002.exr", "shot.0002.png"}));
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace tessera::scheduler
