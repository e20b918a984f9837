// Integrators against answers known in closed form, and against an independent renderer.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "renderer/frame_renderer.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/image_metrics.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

TEST(Furnace, ClosedEmittingSphereRendersToLeOverOneMinusRho) {
  for (double rho : {0.5, 0.8}) {
    v1::Scene s;
    setCamera(s, vec(0, 0, 0), vec(0, 0, 1), 4, 4, 90);
    auto* m = addDiffuse(s, "wall", rho);
    *m->mutable_emission() = rgb(1, 1, 1);
    m->set_two_sided(true);
    addSphere(s, "wall", vec(0, 0, 0), 1);
    s.mutable_render()->set_integrator(v1::INTEGRATOR_PATH);
    s.mutable_render()->set_samples_per_pixel(1024);
    s.mutable_render()->set_max_depth(1000);
    PreparedFrame frame(s, ".", 0);
    ImageBuffer img = renderRect(frame, {0, 0, 4, 4});
    double sum = 0;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) sum += img.at(x, y, 0);
    EXPECT_NEAR(sum / 16, 1.0 / (1 - rho), 0.01 / (1 - rho)) << "rho " << rho;
  }
}

TEST(MotionBlur, SmearLengthIsSpeedTimesShutter) {
  v1::Scene s;
  const int res = 200;
  setCamera(s, vec(0, 0, -5), vec(0, 0, 0), res, res, 30);
  auto* m = s.add_materials();
  m->set_name("glow");
  *m->mutable_emission() = rgb(1, 1, 1);
  auto* o = addSphere(s, "glow", vec(0, 0, 0), 0.1);
  auto* k0 = o->mutable_animation()->add_keyframes();
  k0->set_time(0);
  *k0->mutable_transform()->mutable_translate() = vec(-1, 0, 0);
  auto* k1 = o->mutable_animation()->add_keyframes();
  k1->set_time(1);
  *k1->mutable_transform()->mutable_translate() = vec(1, 0, 0);
  s.mutable_timeline()->set_fps(1);
  s.mutable_timeline()->set_shutter_open(0);
  s.mutable_timeline()->set_shutter_close(0.5);  // speed 2 units/s x 0.5 s = 1 unit of travel
  s.mutable_render()->set_samples_per_pixel(1024);
  PreparedFrame frame(s, ".", 0);
  EXPECT_EQ(frame.plan().movingObjects, 1);
  ImageBuffer row = renderRect(frame, {0, res / 2, res, res / 2 + 1});
  int first = -1, last = -1;
  for (int x = 0; x < res; ++x)
    if (row.at(x, 0, 3) > 0) {
      if (first < 0) first = x;
      last = x;
    }
  ASSERT_GE(first, 0);
  double pixelsPerUnit = frame.camera().pixelsPerTan() / 5.0;
  double expected = (1.0 + 2 * 0.1) * pixelsPerUnit;  // travel plus the sphere's diameter
  // An interval of length L touches between L and L + 2 columns: its length is the count - 1
  // within one pixel.
  EXPECT_NEAR(last - first, expected, 1.0);
  // The camera looks down +z with up +y, so image right is world -x: the smear starts at the
  // image column of world x = -1.1 (right of centre) and ends at x = 0.1.
  double centre = res / 2.0;
  EXPECT_NEAR(last + 0.5, centre + 1.1 * pixelsPerUnit, 1.0);
}

TEST(MotionBlur, ZeroShutterRendersWithoutMotionGeometry) {
  v1::Scene s;
  setCamera(s, vec(0, 0, -5), vec(0, 0, 0), 16, 16, 30);
  addDiffuse(s, "white", 0.5);
  auto* o = addSphere(s, "white", vec(0, 0, 0), 0.5);
  auto* k0 = o->mutable_animation()->add_keyframes();
  k0->set_time(0);
  auto* k1 = o->mutable_animation()->add_keyframes();
  k1->set_time(1);
  *k1->mutable_transform()->mutable_translate() = vec(1, 0, 0);
  PreparedFrame frame(s, ".", 0);
  EXPECT_EQ(frame.plan().movingObjects, 0);
}

v1::Scene featureScene() {
  // Gloss, glass, an area light, a moving sphere and a lens: every sampled dimension.
  v1::Scene s;
  setCamera(s, vec(0, 1, -4), vec(0, 0.5, 0), 64, 48, 45);
  s.mutable_camera()->mutable_lens()->set_aperture_radius(0.05);
  s.mutable_camera()->mutable_lens()->set_focus_distance(4);
  addDiffuse(s, "floor", 0.6);
  auto* gloss = s.add_materials();
  gloss->set_name("gloss");
  *gloss->mutable_specular() = rgb(0.8, 0.8, 0.8);
  gloss->set_shininess(40);
  auto* glass = s.add_materials();
  glass->set_name("glass");
  *glass->mutable_transmission() = rgb(1, 1, 1);
  glass->set_ior(1.5);
  glass->set_transmission_gloss(200);
  addQuad(s, "floor", vec(-5, 0, -5), vec(0, 0, 10), vec(10, 0, 0));
  addSphere(s, "gloss", vec(-0.8, 0.5, 0), 0.5);
  auto* g = addSphere(s, "glass", vec(0.8, 0.5, 0), 0.5);
  auto* k0 = g->mutable_animation()->add_keyframes();
  k0->set_time(0);
  auto* k1 = g->mutable_animation()->add_keyframes();
  k1->set_time(1);
  *k1->mutable_transform()->mutable_translate() = vec(0, 0.5, 0);
  s.mutable_timeline()->set_shutter_close(0.5);
  auto* l = s.add_lights()->mutable_rect();
  *l->mutable_corner() = vec(-1, 3, -1);
  *l->mutable_edge1() = vec(2, 0, 0);
  *l->mutable_edge2() = vec(0, 0, 2);
  *l->mutable_radiance() = rgb(5, 5, 5);
  auto* p = s.add_lights()->mutable_point();
  *p->mutable_position() = vec(2, 2, -2);
  *p->mutable_intensity() = rgb(3, 3, 3);
  s.mutable_render()->set_samples_per_pixel(16);
  s.mutable_render()->set_adaptive_threshold(0.05);
  return s;
}

TEST(Determinism, ThreadsAndTileSizesDoNotChangeOnePixel) {
  v1::Scene s = featureScene();
  for (auto integrator : {v1::INTEGRATOR_DISTRIBUTED, v1::INTEGRATOR_PATH}) {
    s.mutable_render()->set_integrator(integrator);
    PreparedFrame frame(s, ".", 0);
    ImageBuffer a, b;
    tbb::task_arena one(1), two(2);
    one.execute([&] { a = renderFrame(frame, 16); });
    two.execute([&] { b = renderFrame(frame, 64); });
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)));
    double sum = 0;
    for (float v : a.pixels) sum += v;
    EXPECT_GT(sum, 0);
  }
}

TEST(AgainstCycles, PathTracedCornellBoxIsWithinCyclesOwnErrorAndKeepsConverging) {
  const std::string dir = std::string(TESSERA_SOURCE_DIR) + "/../shared/scenes/cornell-box/";
  v1::Scene s =
      loadSceneFile(std::string(TESSERA_SOURCE_DIR) + "/scenes/cornell-box/cornell_box.txtpb");
  s.mutable_camera()->set_width(128);
  s.mutable_camera()->set_height(128);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_PATH);
  ExrImage ref = readExrFile(dir + "reference/cycles_ref_128.exr");
  auto errorAt = [&](uint32_t spp) {
    s.mutable_render()->set_samples_per_pixel(spp);
    PreparedFrame frame(s, std::string(TESSERA_SOURCE_DIR) + "/scenes/cornell-box", 0);
    ImageBuffer img = renderFrame(frame, 64);
    return compareImages(img, ref.image, 1.5);
  };
  ImageError e64 = errorAt(64), e256 = errorAt(256);
  // Cycles' own 256-sample render scores 4.1e-4 with this measure.
  EXPECT_LT(e256.relMse, 1.5 * 4.1e-4);
  // Unbiased: four times the samples cut the error by about four (not to a floor).
  EXPECT_GT(e64.relMse / e256.relMse, 2.8);
  EXPECT_NEAR(e256.meanTest, e256.meanRef, 0.01 * e256.meanRef);
}

}  // namespace
}  // namespace tessera
