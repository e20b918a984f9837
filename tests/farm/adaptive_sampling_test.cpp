// Farm-level adaptive sampling end to end: real workers upload tile statistics, the master adds
// sample passes for the noisy tiles and merges them, and the frame is the same bytes with one
// worker or three, and (within float rounding) a uniform render of each tile's total samples.
#include <gtest/gtest.h>

#include <map>

#include "farm_fixture.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"

namespace tessera::node::testing {
namespace {

v1::Scene adaptiveScene() {
  v1::Scene scene =
      loadSceneFile(std::string(TESSERA_SOURCE_DIR) + "/scenes/distributed-effects.txtpb");
  scene.mutable_camera()->set_width(64);
  scene.mutable_camera()->set_height(48);
  scene.mutable_render()->set_samples_per_pixel(4);
  scene.mutable_render()->set_tile_size(16);
  scene.mutable_render()->mutable_output()->set_pixel_type(v1::PIXEL_FLOAT);
  scene.mutable_render()->mutable_output()->add_channels("samples");
  return scene;
}

using Rendered = FarmRender;

Rendered renderOnFarm(int workers, const std::string& name) {
  v1::JobSpec spec;
  spec.set_name("adaptive");
  *spec.mutable_scene() = adaptiveScene();
  spec.set_output_pattern("adaptive.exr");
  spec.mutable_adaptive()->set_target_error(0.02);
  spec.mutable_adaptive()->set_max_samples_per_pixel(64);
  return renderJobOnFarm(workers, name, spec);
}

TEST(FarmAdaptiveSampling, FrameIsTheSameBytesWhateverTheWorkersAndEqualsAUniformRenderPerTile) {
  const Rendered one = renderOnFarm(1, "one");
  ASSERT_EQ(one.status.state(), v1::JOB_DONE) << one.status.error();
  const Rendered three = renderOnFarm(3, "three");
  ASSERT_EQ(three.status.state(), v1::JOB_DONE) << three.status.error();
  EXPECT_EQ(one.bytes, three.bytes);
  EXPECT_EQ(one.status.sample_passes(), three.status.sample_passes());
  EXPECT_EQ(one.status.sample_passes_done(), one.status.sample_passes());
  // Some tiles needed passes and some did not.
  EXPECT_GT(one.status.sample_passes(), 0u);
  EXPECT_LT(one.status.sample_passes(), one.status.tiles_total() - one.status.sample_passes());

  // Each tile against one render of all its samples: its total is the merged samples.Y.
  const auto directory = scratch("frame");
  { std::ofstream(directory / "adaptive.exr", std::ios::binary) << one.bytes; }
  const ExrImage frame = readExrFile(directory / "adaptive.exr");
  const int samplesChannel = frame.image.channelIndex("samples.Y");
  ASSERT_GE(samplesChannel, 0);
  const auto prepared = prepareFrame(adaptiveScene(), ".", one.status.frame_start());
  std::map<uint32_t, int> tilesBySamples;
  double worst = 0;
  for (int ty = 0; ty < 48; ty += 16)
    for (int tx = 0; tx < 64; tx += 16) {
      const auto total = static_cast<uint32_t>(frame.image.at(tx, ty, samplesChannel));
      tilesBySamples[total]++;
      const ImageBuffer uniform = renderRect(*prepared, {tx, ty, tx + 16, ty + 16}, nullptr,
                                             nullptr, SampleRange{0, total});
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
          EXPECT_EQ(frame.image.at(tx + x, ty + y, samplesChannel),
                    uniform.at(x, y, samplesChannel));
          for (int c = 0; c < 3; ++c) {
            const double expected = uniform.at(x, y, c), got = frame.image.at(tx + x, ty + y, c);
            worst = std::max(worst, std::abs(got - expected) / std::max(std::abs(expected), 1e-3));
          }
        }
    }
  EXPECT_GT(tilesBySamples.size(), 1u);
  EXPECT_EQ(tilesBySamples.count(4) + tilesBySamples.count(8) + tilesBySamples.count(16) +
                tilesBySamples.count(32) + tilesBySamples.count(64),
            tilesBySamples.size());
  EXPECT_LT(worst, 1e-6);  // the merge is the uniform render up to float rounding of the passes
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace tessera::node::testing
