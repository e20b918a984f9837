// `tessera submit` takes the scene and quality flags of `tessera render`: an OBJ framed with
// --res and the camera flags renders on the farm to the pixels `render --in-process` gives.
#include <gtest/gtest.h>

#include "process_farm.h"
#include "renderer/image_io/exr_file.h"

namespace tessera::node {
namespace {

using testing::ProcessFarm;

TEST(FarmSubmitFlags, AnObjFramedOnTheCommandLineRendersAsItDoesLocally) {
  const std::filesystem::path box = std::string(TESSERA_SOURCE_DIR) + "/scenes/cornell-box";
  ProcessFarm farm("submit-flags", box);
  ASSERT_TRUE(farm.started()) << farm.master->output();
  const std::vector<std::string> flags = {
      "--res",       "36x24",     "--look-from",  "278,273,-800",
      "--look-at",   "278,273,0", "--up",         "0,1,0",
      "--fov",       "39.3",      "--integrator", "path",
      "--spp",       "2",         "--max-depth",  "3",
      "--tile-size", "16"};
  std::vector<std::string> submit = {"submit", (box / "cornell_box.obj").string(), "-o", "box.exr",
                                     "--watch"};
  submit.insert(submit.end(), flags.begin(), flags.end());
  const auto farmRun = farm.tessera(submit, "submit");
  ASSERT_EQ(farmRun.exitCode, 0) << farmRun.output << farm.master->output();
  EXPECT_NE(farmRun.output.find("6/6 tiles"), std::string::npos) << farmRun.output;

  std::vector<std::string> render = {"render",       (box / "cornell_box.obj").string(),
                                     "-o",           (farm.root / "local.exr").string(),
                                     "--in-process", "--quiet"};
  render.insert(render.end(), flags.begin(), flags.end());
  const auto localRun = farm.local(render, "render");
  ASSERT_EQ(localRun.exitCode, 0) << localRun.output;

  const ExrImage farmImage = readExrFile(farm.root / "out" / "box.exr");
  const ExrImage localImage = readExrFile(farm.root / "local.exr");
  EXPECT_EQ(farmImage.image.width, 36);
  EXPECT_EQ(farmImage.image.height, 24);
  EXPECT_EQ(farmImage.image.pixels, localImage.image.pixels);
}

TEST(FarmSubmitFlags, ABadSceneFlagIsRefusedBeforeAnythingIsSubmitted) {
  ProcessFarm farm("submit-flags-bad");
  ASSERT_TRUE(farm.started()) << farm.master->output();
  const auto scene = farm.writeScene(testing::smallScene(40, 30, 16)).string();
  const auto badRes = farm.tessera({"submit", scene, "-o", "r.exr", "--res", "40by30"}, "res");
  EXPECT_EQ(badRes.exitCode, 2);
  EXPECT_NE(badRes.output.find("--res: expected WxH"), std::string::npos) << badRes.output;
  const auto badEye =
      farm.tessera({"submit", scene, "-o", "e.exr", "--look-from", "1,2"}, "look-from");
  EXPECT_EQ(badEye.exitCode, 2);
  EXPECT_NE(badEye.output.find("--look-from: expected X,Y,Z"), std::string::npos) << badEye.output;
  const auto badQuality =
      farm.tessera({"submit", scene, "-o", "q.exr", "--quality", "ultra"}, "quality");
  EXPECT_NE(badQuality.exitCode, 0);
  EXPECT_NE(badQuality.output.find("--quality"), std::string::npos) << badQuality.output;
  const auto status = farm.tessera({"status", "--all"}, "status");
  EXPECT_EQ(status.exitCode, 0) << status.output;
  EXPECT_EQ(status.output.find("j-"), std::string::npos) << "a refused submit left a job";
}

}  // namespace
}  // namespace tessera::node
