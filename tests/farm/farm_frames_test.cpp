// Jobs carry an explicit frame list: `--frames 1,5,9` renders exactly those frames, and the
// list survives a master restart.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "farm_fixture.h"
#include "process_farm.h"

namespace tessera::node {
namespace {

using testing::FarmHarness;
using testing::PatternBackend;
using testing::ProcessFarm;

std::vector<std::string> exrFilesIn(const std::filesystem::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(directory))
    if (entry.path().extension() == ".exr") names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string refusedField(FarmHarness& farm, const v1::JobSpec& spec) {
  try {
    farm.client().submit(spec);
  } catch (const FarmCallError& error) {
    EXPECT_EQ(error.code, grpc::StatusCode::INVALID_ARGUMENT) << error.what();
    return error.what();
  }
  return "accepted";
}

TEST(FarmFrames, AnExplicitListRendersExactlyThoseFramesAndSurvivesARestart) {
  FarmHarness farm("frames");
  farm.startMaster();
  farm.startWorkers(2, std::make_shared<PatternBackend>());
  v1::JobSpec spec = testing::smallJob("list/shot.####.exr");
  spec.clear_frame_start();
  spec.clear_frame_end();
  for (int frame : {9, 2, 5}) spec.add_frames(frame);
  const std::string id = farm.client().submit(spec);
  const v1::JobStatus done = farm.waitForJob(id);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  EXPECT_EQ(done.frame_count(), 3u);
  EXPECT_EQ(done.frame_start(), 2);
  EXPECT_EQ(done.frame_end(), 9);
  EXPECT_EQ(done.frames_done(), 3u);
  EXPECT_EQ(done.tiles_total(), 3u * 12u);
  EXPECT_EQ(exrFilesIn(farm.options.outputRoot / "list"),
            (std::vector<std::string>{"shot.0002.exr", "shot.0005.exr", "shot.0009.exr"}));
  farm.stopWorkers();
  farm.master.reset();
  farm.startMaster();
  const v1::JobStatus restored = farm.client().status(id);
  EXPECT_EQ(restored.frame_count(), 3u);
  EXPECT_EQ(restored.frame_start(), 2);
  EXPECT_EQ(restored.frame_end(), 9);
}

TEST(FarmFrames, AListThatCannotBeRenderedIsRefusedNamingTheField) {
  FarmHarness farm("frames-refused");
  farm.options.limits.render.maxFrames = 4;
  farm.startMaster();
  v1::JobSpec twice = testing::smallJob("t.####.exr");
  twice.clear_frame_start();
  twice.clear_frame_end();
  for (int frame : {1, 3, 1}) twice.add_frames(frame);
  EXPECT_NE(refusedField(farm, twice).find("spec.frames[2]: frame 1 is already spec.frames[0]"),
            std::string::npos);
  v1::JobSpec both = testing::smallJob("b.####.exr");
  both.add_frames(4);
  EXPECT_NE(refusedField(farm, both).find("spec.frames: give either frames or"), std::string::npos);
  v1::JobSpec many = testing::smallJob("m.####.exr");
  many.clear_frame_start();
  many.clear_frame_end();
  for (int frame = 0; frame < 5; ++frame) many.add_frames(frame * 10);
  EXPECT_NE(refusedField(farm, many).find("spec.frames: 5 frames, the limit is 4"),
            std::string::npos);
  EXPECT_TRUE(farm.client().list(true).empty());
}

// The same through the `tessera` binary: a master and a worker process, `submit --frames`.
TEST(FarmFrames, SubmitFramesSpecFromTheCommandLine) {
  ProcessFarm farm("frames-cli");
  ASSERT_TRUE(farm.started()) << farm.master->output();
  const auto scene = farm.writeScene(testing::smallScene(40, 30, 16)).string();
  const auto bad =
      farm.tessera({"submit", scene, "-o", "bad.####.exr", "--frames", "1-3,7-x"}, "bad");
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.output.find("--frames: frame spec part '7-x': expected the last frame"),
            std::string::npos)
      << bad.output;
  const auto submit =
      farm.tessera({"submit", scene, "-o", "f.####.exr", "--frames", "1-5x2,8", "--watch"}, "ok");
  ASSERT_EQ(submit.exitCode, 0) << submit.output;
  EXPECT_NE(submit.output.find("4/4 frames"), std::string::npos) << submit.output;
  EXPECT_EQ(exrFilesIn(farm.root / "out"),
            (std::vector<std::string>{"f.0001.exr", "f.0003.exr", "f.0005.exr", "f.0008.exr"}));
}

}  // namespace
}  // namespace tessera::node
