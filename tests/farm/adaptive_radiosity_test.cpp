// Farm-level adaptive sampling of a frame lit through radiosity: the hybrid integrator's tiles
// wait for the farm's radiosity solve, real workers upload their statistics, the master adds
// sample passes for the noisy ones, and the frame is the same bytes with one worker or two and
// each tile (up to the float rounding of its passes) one render of all its samples.
#include <gtest/gtest.h>

#include <set>

#include "farm_fixture.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"

namespace tessera::node::testing {
namespace {

v1::Scene hybridScene() {
  v1::Scene scene = loadSceneFile(std::string(TESSERA_SOURCE_DIR) + "/scenes/radiosity-cube.txtpb");
  scene.mutable_camera()->set_width(32);
  scene.mutable_camera()->set_height(32);
  scene.mutable_render()->set_integrator(v1::INTEGRATOR_HYBRID);
  scene.mutable_render()->set_samples_per_pixel(2);
  scene.mutable_render()->set_tile_size(8);
  scene.mutable_render()->mutable_output()->set_pixel_type(v1::PIXEL_FLOAT);
  scene.mutable_render()->mutable_output()->add_channels("samples");
  auto* radiosity = scene.mutable_render()->mutable_radiosity();
  radiosity->set_patch_size(0.25);
  radiosity->set_hemicube_resolution(32);
  radiosity->set_shooting_threshold(0.02);
  return scene;
}

using Rendered = FarmRender;

Rendered renderOnFarm(int workers, const std::string& name) {
  v1::JobSpec spec;
  spec.set_name("adaptive-hybrid");
  *spec.mutable_scene() = hybridScene();
  spec.set_output_pattern("hybrid.exr");
  spec.mutable_adaptive()->set_target_error(0.05);
  spec.mutable_adaptive()->set_max_samples_per_pixel(16);
  return renderJobOnFarm(workers, name, spec);
}

TEST(FarmAdaptiveRadiosity, HybridFrameGetsSamplePassesAndIsTheSameBytesWithOneOrTwoWorkers) {
  const Rendered one = renderOnFarm(1, "hybrid-one");
  ASSERT_EQ(one.status.state(), v1::JOB_DONE) << one.status.error();
  const Rendered two = renderOnFarm(2, "hybrid-two");
  ASSERT_EQ(two.status.state(), v1::JOB_DONE) << two.status.error();
  EXPECT_GT(one.status.sample_passes(), 0u) << "no tile got a further pass";
  EXPECT_EQ(one.status.sample_passes_done(), one.status.sample_passes());
  EXPECT_EQ(one.status.sample_passes(), two.status.sample_passes());
  ASSERT_FALSE(one.bytes.empty());
  EXPECT_EQ(one.bytes, two.bytes);

  // The farm's radiosity solution is the in-process one, so each tile can be rendered here
  // uniformly with its merged sample count.
  const auto directory = scratch("hybrid-frame");
  { std::ofstream(directory / "hybrid.exr", std::ios::binary) << one.bytes; }
  const ExrImage frame = readExrFile(directory / "hybrid.exr");
  const int samplesChannel = frame.image.channelIndex("samples.Y");
  ASSERT_GE(samplesChannel, 0);
  const auto prepared = prepareFrame(hybridScene(), ".", one.status.frame_start());
  std::set<uint32_t> totals;
  double worst = 0;
  for (int ty = 0; ty < 32; ty += 8)
    for (int tx = 0; tx < 32; tx += 8) {
      const auto total = static_cast<uint32_t>(frame.image.at(tx, ty, samplesChannel));
      totals.insert(total);
      const ImageBuffer uniform =
          renderRect(*prepared, {tx, ty, tx + 8, ty + 8}, nullptr, nullptr, SampleRange{0, total});
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
          EXPECT_EQ(frame.image.at(tx + x, ty + y, samplesChannel),
                    uniform.at(x, y, samplesChannel));
          for (int c = 0; c < 3; ++c) {
            const double expected = uniform.at(x, y, c), got = frame.image.at(tx + x, ty + y, c);
            worst = std::max(worst, std::abs(got - expected) / std::max(std::abs(expected), 1e-3));
          }
        }
    }
  EXPECT_GT(totals.size(), 1u) << "every tile got the same number of samples";
  EXPECT_LT(worst, 1e-6);
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace tessera::node::testing
