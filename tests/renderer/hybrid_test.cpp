// The hybrid integrator (distributed ray tracing + radiosity for diffuse indirect light) on the
// Cornell box against the converged Cycles reference, at the default radiosity settings.
#include <gtest/gtest.h>

#include "renderer/frame_renderer.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/image_metrics.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"

namespace tessera {
namespace {

TEST(Hybrid, CornellBoxAtDefaultSettingsIsCloseToTheReference) {
  const std::string root = std::string(TESSERA_SOURCE_DIR) + "/scenes/cornell-box";
  v1::Scene s = loadSceneFile(root + "/cornell_box.txtpb");
  s.mutable_camera()->set_width(128);
  s.mutable_camera()->set_height(128);
  s.mutable_render()->set_samples_per_pixel(16);
  ExrImage ref = readExrFile(std::string(TESSERA_SOURCE_DIR) +
                             "/../shared/scenes/cornell-box/reference/cycles_ref_128.exr");
  s.mutable_render()->set_integrator(v1::INTEGRATOR_DISTRIBUTED);
  ImageError direct = compareImages(renderFrame(*prepareFrame(s, root, 0), 64), ref.image, 1.5);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_HYBRID);
  auto frame = prepareFrame(s, root, 0);
  ASSERT_NE(frame->radiosity(), nullptr);
  ImageError hybrid = compareImages(renderFrame(*frame, 64), ref.image, 1.5);
  // Recorded in docs/PERFORMANCE.md; the bound leaves room for noise, not for a lost bounce.
  EXPECT_LT(hybrid.relMse, 1e-3);  // measured 3.3e-4 at 16 spp
  // Indirect light is a large part of the box's light: without it the error is far larger, and
  // with it the mean brightness matches the reference.
  EXPECT_GT(direct.relMse, 10 * hybrid.relMse);
  EXPECT_NEAR(hybrid.meanTest, hybrid.meanRef, 0.03 * hybrid.meanRef);
  std::printf("hybrid relMSE %.3g (direct only %.3g), mean %.4g vs %.4g\n", hybrid.relMse,
              direct.relMse, hybrid.meanTest, hybrid.meanRef);
}

}  // namespace
}  // namespace tessera
