// A checkerboard receding to the horizon, through the whole pipeline at 16 spp: where a pixel
// covers many squares the footprint filter (camera ray differentials -> (s, t) footprint ->
// box-filtered checker) must give the mean grey in every sample, so the far region converges
// with low variance instead of aliasing; near the camera the squares stay sharp.
#include "renderer/prepared_frame.h"
// (the proto-including header first; see surface_scenes.h)

#include <gtest/gtest.h>

#include "renderer/frame_renderer.h"
#include "tests/surface/surface_scenes.h"

namespace tessera {
namespace {
using namespace tessera::testing;
using namespace tessera::surface_testing;

v1::Scene checkerFloor() {
  v1::Scene s;
  setCamera(s, vec(0, 1, 0), vec(0, 0.7, -10), 64, 64, 40);
  auto* m = s.add_materials();
  m->set_name("checker");
  *m->mutable_diffuse() = rgb(0.9, 0.9, 0.9);
  m->mutable_mapping()->set_kind(v1::TextureMapping::MAPPING_PLANAR);
  *m->mutable_mapping()->mutable_axis() = vec(0, 1, 0);
  *m->mutable_mapping()->mutable_reference() = vec(1, 0, 0);
  auto* p = m->mutable_procedural();
  p->set_kind(v1::ProceduralTexture::PROCEDURAL_CHECKER_2D);
  *p->mutable_color_a() = rgb(0.8, 0.8, 0.8);
  *p->mutable_color_b() = rgb(0.1, 0.1, 0.1);
  p->set_frequency(2);  // squares of half a unit
  addQuad(s, "checker", vec(-2000, 0, -2000), vec(0, 0, 4000), vec(4000, 0, 0));
  s.mutable_render()->set_samples_per_pixel(16);
  s.mutable_render()->mutable_output()->add_channels("albedo");
  return s;
}

TEST(CheckerHorizon, FarRegionConvergesToTheMeanGreyWithoutAliasing) {
  v1::Scene s = checkerFloor();
  PreparedFrame frame(s, ".", 0);
  ImageBuffer img = renderFrame(frame, 16);
  const int iAlbedo = img.channelIndex("albedo.R");
  ASSERT_GE(iAlbedo, 0);
  // Find the horizon: the first row from the top that hits the floor in every pixel.
  int horizon = 0;
  while (horizon < img.height && img.at(0, horizon, 3) < 1.0f) ++horizon;
  ASSERT_GT(horizon, 2);
  ASSERT_LT(horizon, img.height - 20);
  const double grey = 0.5 * (0.8 + 0.1);
  // Rows just below the horizon: each pixel spans dozens of squares.
  RegionStats far = regionStats(img, iAlbedo, 0, horizon + 1, img.width, horizon + 6);
  EXPECT_NEAR(far.mean, grey, 0.02 * grey);
  EXPECT_LT(far.stddev, 0.02) << "far rows alias";
  // The bottom rows: squares larger than pixels keep their full contrast.
  RegionStats near = regionStats(img, iAlbedo, 0, img.height - 8, img.width, img.height);
  EXPECT_GT(near.stddev, 0.25);
}

}  // namespace
}  // namespace tessera
