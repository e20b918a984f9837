// The bias of the hybrid that `auto` picks at few samples per pixel (coarse radiosity for the
// indirect light), on diffuse rooms unlike the Cornell box: other proportions, light sizes and
// placements, an emitter that also reflects. Reference: the path tracer (unbiased) at many
// samples. Both images are averaged over 2 x 2 pixel blocks before the comparison, so the
// reference's own noise is far below the bound while a wrong or too coarse indirect term (which
// spans many pixels) still shows in full.
#include <gtest/gtest.h>

#include <cstdio>

#include "renderer/frame_renderer.h"
#include "renderer/image_metrics.h"
#include "renderer/prepared_frame.h"
#include "renderer/tile_renderer.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

// A quad whose front side (the one radiosity reflects from) faces `facing`.
void addFacingQuad(v1::Scene& s, const std::string& material, v1::Vec3 corner, v1::Vec3 e1,
                   v1::Vec3 e2, Vec3 facing) {
  Vec3 a(e1.x(), e1.y(), e1.z()), b(e2.x(), e2.y(), e2.z());
  if (a.cross(b).dot(facing) < 0) std::swap(e1, e2);
  addQuad(s, material, corner, e1, e2);
}

struct Room {
  double w, h, d;
};

// A closed room [0,w] x [0,h] x [0,d], red left wall, green right wall, grey elsewhere, seen
// from just inside the front wall.
v1::Scene roomScene(const Room& r) {
  v1::Scene s;
  setCamera(s, vec(r.w / 2, r.h / 2, 0.05 * r.d), vec(r.w / 2, r.h / 2, r.d), 32, 32, 75);
  addDiffuse(s, "grey", 0.7);
  auto* red = s.add_materials();
  red->set_name("red");
  *red->mutable_diffuse() = rgb(0.7, 0.15, 0.1);
  auto* green = s.add_materials();
  green->set_name("green");
  *green->mutable_diffuse() = rgb(0.15, 0.6, 0.15);
  const double w = r.w, h = r.h, d = r.d;
  addFacingQuad(s, "grey", vec(0, 0, 0), vec(w, 0, 0), vec(0, 0, d), Vec3(0, 1, 0));    // floor
  addFacingQuad(s, "grey", vec(0, h, 0), vec(w, 0, 0), vec(0, 0, d), Vec3(0, -1, 0));   // ceiling
  addFacingQuad(s, "grey", vec(0, 0, d), vec(w, 0, 0), vec(0, h, 0), Vec3(0, 0, -1));   // back
  addFacingQuad(s, "grey", vec(0, 0, 0), vec(w, 0, 0), vec(0, h, 0), Vec3(0, 0, 1));    // front
  addFacingQuad(s, "red", vec(0, 0, 0), vec(0, h, 0), vec(0, 0, d), Vec3(1, 0, 0));     // left
  addFacingQuad(s, "green", vec(w, 0, 0), vec(0, h, 0), vec(0, 0, d), Vec3(-1, 0, 0));  // right
  s.mutable_render()->set_max_depth(64);
  return s;
}

v1::Material* addEmitter(v1::Scene& s, const std::string& name, double radiance, double rho) {
  auto* m = s.add_materials();
  m->set_name(name);
  *m->mutable_emission() = rgb(radiance, radiance, radiance * 0.8);
  if (rho > 0) *m->mutable_diffuse() = rgb(rho, rho, rho);
  return m;
}

// Mean over 2 x 2 blocks.
ImageBuffer blockMean(const ImageBuffer& in) {
  ImageBuffer out(in.width / 2, in.height / 2, {"R", "G", "B"});
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c)
        out.at(x, y, c) = 0.25f * (in.at(2 * x, 2 * y, c) + in.at(2 * x + 1, 2 * y, c) +
                                   in.at(2 * x, 2 * y + 1, c) + in.at(2 * x + 1, 2 * y + 1, c));
  return out;
}

ImageBuffer render(v1::Scene s, v1::Integrator integrator, uint32_t spp, IntegratorKind expect) {
  s.mutable_render()->set_integrator(integrator);
  s.mutable_render()->set_samples_per_pixel(spp);
  auto frame = prepareFrame(s, ".", 0);
  EXPECT_EQ(frame->plan().integrator, expect);
  return blockMean(renderFrame(*frame, 32));
}

void expectSmallBias(const std::string& name, const v1::Scene& s) {
  const ImageBuffer path = render(s, v1::INTEGRATOR_PATH, 1024, IntegratorKind::kPath);
  {
    const ImageBuffer hybrid =
        render(s, v1::INTEGRATOR_AUTO, kAutoGatherMinSamples - 1, IntegratorKind::kHybrid);
    const ImageError e = compareImages(hybrid, path, 1.5);
    std::printf("%s: hybrid vs path relMSE %.3g (2x2 blocks), mean %.4g vs %.4g\n", name.c_str(),
                e.relMse, e.meanTest, e.meanRef);
    // Measured 1.9e-4, 1.8e-4, 2.7e-4 and 2.6e-4 with exposed patch areas (5.4e-4 for the
    // emitting floor panel before: the floor under it darkened the floor beside it; see
    // docs/PERFORMANCE.md), far below a lost or doubled bounce (direct light alone: ~1e-1).
    EXPECT_LT(e.relMse, 4e-4) << name;
    EXPECT_NEAR(e.meanTest, e.meanRef, 0.03 * e.meanRef) << name;
  }
  {
    // From kAutoGatherMinSamples auto gathers one traced diffuse bounce before it reads the
    // coarse solution: the patches' error is averaged over each point's hemisphere.
    const ImageBuffer gathered = render(s, v1::INTEGRATOR_AUTO, 256, IntegratorKind::kHybrid);
    const ImageError e = compareImages(gathered, path, 1.5);
    std::printf("%s: gathering hybrid vs path relMSE %.3g (2x2 blocks), mean %.4g vs %.4g\n",
                name.c_str(), e.relMse, e.meanTest, e.meanRef);
    EXPECT_LT(e.relMse, 2e-4) << name;
    EXPECT_NEAR(e.meanTest, e.meanRef, 0.01 * e.meanRef) << name;
  }
}

TEST(HybridBias, TallRoomWithASmallCeilingLight) {
  const Room r{1.0, 2.5, 1.0};
  v1::Scene s = roomScene(r);
  addEmitter(s, "light", 40.0, 0.0);
  addFacingQuad(s, "light", vec(0.4, r.h - 1e-3, 0.4), vec(0.2, 0, 0), vec(0, 0, 0.2),
                Vec3(0, -1, 0));
  expectSmallBias("tall room, small ceiling light", s);
}

TEST(HybridBias, WideLowRoomWithALargeWallLight) {
  const Room r{3.0, 1.0, 2.0};
  v1::Scene s = roomScene(r);
  addEmitter(s, "light", 2.0, 0.0);
  addFacingQuad(s, "light", vec(1e-3, 0.2, 0.6), vec(0, 0.6, 0), vec(0, 0, 1.0), Vec3(1, 0, 0));
  expectSmallBias("wide low room, large wall light", s);
}

TEST(HybridBias, EmitterThatAlsoReflectsOnTheFloor) {
  const Room r{1.5, 1.5, 1.5};
  v1::Scene s = roomScene(r);
  addEmitter(s, "glow", 6.0, 0.5);
  addFacingQuad(s, "glow", vec(0.1, 1e-3, 0.7), vec(0.5, 0, 0), vec(0, 0, 0.5), Vec3(0, 1, 0));
  expectSmallBias("emitting and reflecting floor panel", s);
}

// Disk and sphere lights are meshed into the solve as emitters, as a rect light's quad is:
// without that, auto traced them directly and the rooms had no indirect light at all.
TEST(HybridBias, RoomLitByACeilingDiskLight) {
  const Room r{1.2, 1.6, 1.2};
  v1::Scene s = roomScene(r);
  auto* disk = s.add_lights()->mutable_disk();
  *disk->mutable_center() = vec(0.6, r.h - 1e-3, 0.6);
  *disk->mutable_normal() = vec(0, -1, 0);
  disk->set_radius(0.15);
  *disk->mutable_radiance() = rgb(20, 20, 16);
  expectSmallBias("room lit by a ceiling disk light", s);
}

// An emissive sphere among the scene's objects is sampled as a sphere light of its radiance:
// under Cook's integrators (and the hybrid's traced direct light) its light used to reach a
// diffuse surface only through rare BSDF rays, so the room rendered black.
TEST(SceneEmitters, AGlowingSphereObjectLightsTheRoomAsASphereLightDoes) {
  const Room r{1.4, 1.2, 1.4};
  v1::Scene light = roomScene(r);
  auto* sphere = light.add_lights()->mutable_sphere();
  *sphere->mutable_center() = vec(0.5, 0.8, 0.8);
  sphere->set_radius(0.08);
  *sphere->mutable_radiance() = rgb(30, 30, 24);
  v1::Scene object = roomScene(r);
  addEmitter(object, "glow", 30.0, 0.0);
  addSphere(object, "glow", vec(0.5, 0.8, 0.8), 0.08);
  const ImageBuffer lit =
      render(light, v1::INTEGRATOR_DISTRIBUTED, 64, IntegratorKind::kDistributed);
  const ImageBuffer glowing =
      render(object, v1::INTEGRATOR_DISTRIBUTED, 64, IntegratorKind::kDistributed);
  const ImageError e = compareImages(glowing, lit, 1.5);
  std::printf("glowing sphere object vs sphere light: relMSE %.3g, mean %.4g vs %.4g\n", e.relMse,
              e.meanTest, e.meanRef);
  EXPECT_GT(e.meanRef, 0.05);
  EXPECT_NEAR(e.meanTest, e.meanRef, 0.01 * e.meanRef);
  EXPECT_LT(e.relMse, 1e-3);
}

}  // namespace
}  // namespace tessera
