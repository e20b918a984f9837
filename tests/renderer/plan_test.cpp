// The render plan models only what a scene requires: each feature is on for scenes
// that need it and off for scenes that do not, and the savings are real (counted rays).
#include <gtest/gtest.h>

#include "renderer/frame_renderer.h"
#include "renderer/prepared_frame.h"
#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/radiosity_settings_proto.h"
#include "renderer/radiosity_bridge.h"
#include "renderer/tile_renderer.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

v1::Scene baseScene() {
  v1::Scene s;
  setCamera(s, vec(0, 1, -4), vec(0, 0.5, 0), 16, 16, 40);
  addDiffuse(s, "white", 0.5);
  addQuad(s, "white", vec(-5, 0, -5), vec(0, 0, 10), vec(10, 0, 0));
  addSphere(s, "white", vec(0, 0.5, 0), 0.5);
  auto* l = s.add_lights()->mutable_point();
  *l->mutable_position() = vec(0, 3, -1);
  *l->mutable_intensity() = rgb(5, 5, 5);
  s.mutable_render()->set_samples_per_pixel(4);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_DISTRIBUTED);
  return s;
}

TEST(Plan, MotionGeometryOnlyForObjectsThatMoveWithinTheShutter) {
  v1::Scene s = baseScene();
  EXPECT_EQ(PreparedFrame(s, ".", 0).plan().movingObjects, 0);
  auto* a = s.mutable_objects(1)->mutable_animation();
  a->add_keyframes()->set_time(0);
  auto* k = a->add_keyframes();
  k->set_time(1);
  *k->mutable_transform()->mutable_translate() = vec(1, 0, 0);
  EXPECT_EQ(PreparedFrame(s, ".", 0).plan().movingObjects, 0);  // the shutter is closed
  s.mutable_timeline()->set_shutter_close(0.5);
  EXPECT_EQ(PreparedFrame(s, ".", 0).plan().movingObjects, 1);
  // Motion that ends before the shutter opens is no motion.
  s.mutable_timeline()->set_shutter_open(2);
  s.mutable_timeline()->set_shutter_close(3);
  EXPECT_EQ(PreparedFrame(s, ".", 0).plan().movingObjects, 0);
}

TEST(Plan, PinholeDrawsNoLensSamplesAndALensDoes) {
  v1::Scene s = baseScene();
  EXPECT_FALSE(PreparedFrame(s, ".", 0).plan().lensSampling);
  s.mutable_camera()->mutable_lens()->set_aperture_radius(0.1);
  s.mutable_camera()->mutable_lens()->set_focus_distance(4);
  EXPECT_TRUE(PreparedFrame(s, ".", 0).plan().lensSampling);
}

TEST(Plan, PointLightsTakeOneShadowRayPerHit) {
  v1::Scene s = baseScene();
  s.mutable_render()->set_max_depth(1);
  PreparedFrame f(s, ".", 0);
  RenderStats stats;
  ImageBuffer img = renderFrame(f, 16, &stats);
  uint64_t hits = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) hits += static_cast<uint64_t>(img.at(x, y, 3) * 4 + 0.5);
  // At most one per hit (none where the light is behind the surface); diffuse surfaces do not
  // recurse in the distributed integrator.
  EXPECT_LE(stats.shadowRays.load(), hits);
  EXPECT_GT(stats.shadowRays.load(), hits / 2);
  EXPECT_EQ(stats.bounceRays.load(), 0u);
}

TEST(Plan, RadiosityOnlyWhereDiffuseSurfacesAndAreaEmittersMeet) {
  v1::Scene s = baseScene();
  s.mutable_render()->set_integrator(v1::INTEGRATOR_AUTO);
  s.mutable_render()->mutable_radiosity()->set_patch_size(1.0);
  {
    // A point light over diffuse surfaces: radiosity carries its indirect light.
    auto f = prepareFrame(s, ".", 0);
    EXPECT_EQ(f->plan().integrator, IntegratorKind::kHybrid);
    EXPECT_NE(f->radiosity(), nullptr);
  }
  {
    // Only a disk light: meshed into the solve, radiosity shoots from it.
    v1::Scene d = s;
    d.clear_lights();
    auto* disk = d.add_lights()->mutable_disk();
    *disk->mutable_center() = vec(0, 3, 0);
    *disk->mutable_normal() = vec(0, -1, 0);
    disk->set_radius(0.5);
    *disk->mutable_radiance() = rgb(5, 5, 5);
    auto f = prepareFrame(d, ".", 0);
    EXPECT_EQ(f->plan().integrator, IntegratorKind::kHybrid);
    EXPECT_NE(f->radiosity(), nullptr);
  }
  {
    // Only a sphere light, which the solve does not shoot from: nothing for it to shoot from.
    v1::Scene d = s;
    d.clear_lights();
    auto* sphere = d.add_lights()->mutable_sphere();
    *sphere->mutable_center() = vec(0, 3, 0);
    sphere->set_radius(0.5);
    *sphere->mutable_radiance() = rgb(5, 5, 5);
    auto f = prepareFrame(d, ".", 0);
    EXPECT_EQ(f->plan().integrator, IntegratorKind::kDistributed);
    EXPECT_EQ(f->radiosity(), nullptr);
  }
  auto* r = s.add_lights()->mutable_rect();
  *r->mutable_corner() = vec(-0.5, 3, -0.5);
  *r->mutable_edge1() = vec(1, 0, 0);
  *r->mutable_edge2() = vec(0, 0, 1);
  *r->mutable_radiance() = rgb(5, 5, 5);
  {
    auto f = prepareFrame(s, ".", 0);
    EXPECT_EQ(f->plan().integrator, IntegratorKind::kHybrid);
    EXPECT_NE(f->radiosity(), nullptr);
  }
  // Mirrors only: no diffuse interreflection to model.
  auto* m = s.mutable_materials(0);
  m->clear_diffuse();
  *m->mutable_specular() = rgb(0.9, 0.9, 0.9);
  m->set_mirror(true);
  {
    auto f = prepareFrame(s, ".", 0);
    EXPECT_EQ(f->plan().integrator, IntegratorKind::kDistributed);
    EXPECT_EQ(f->radiosity(), nullptr);
  }
}

// shooter_group (grouped shooters) is off unless the scene sets it, for an explicit solve and for
// the cheap hybrid alike; a bad value is refused by name; the plan's estimate counts a row and
// shots per group, not per patch.
TEST(Plan, ShooterGroupsAreTheScenesChoiceAndThePlanCountsThem) {
  v1::RadiositySettings proto;
  EXPECT_EQ(radiosity::fromProto(proto).shooterGroup, 1);
  EXPECT_EQ(radiositySettingsFor(proto, true, RadiosityInput{}).shooterGroup, kHybridShooterGroup);
  proto.set_shooter_group(4);
  EXPECT_EQ(radiosity::fromProto(proto).shooterGroup, 4);
  EXPECT_EQ(radiositySettingsFor(proto, true, RadiosityInput{}).shooterGroup, 4);
  proto.set_shooter_group(3);
  try {
    radiosity::fromProto(proto);
    ADD_FAILURE() << "shooter_group 3 was accepted";
  } catch (const radiosity::RadiosityError& e) {
    EXPECT_NE(std::string(e.what()).find("shooter_group"), std::string::npos) << e.what();
  }
  v1::Scene s = baseScene();
  s.mutable_render()->set_integrator(v1::INTEGRATOR_AUTO);
  const SceneGeometry geometry = buildSceneGeometry(s, ".", 0.0, 0.0);
  auto estimate = [&](int group) {
    if (group > 0) s.mutable_render()->mutable_radiosity()->set_shooter_group(group);
    for (const auto& n : planFrame(s, 0, summarizeGeometry(s, geometry)).notes)
      if (n.rfind("radiosity:", 0) == 0) return n;
    return std::string();
  };
  const std::string ungrouped = estimate(0), grouped = estimate(2);
  EXPECT_EQ(ungrouped.find("groups"), std::string::npos) << ungrouped;
  EXPECT_NE(grouped.find("groups of 2 x 2"), std::string::npos) << grouped;
}

TEST(Plan, PlanningEstimatesTheRadiositySolveWithoutSolvingIt) {
  v1::Scene s = baseScene();
  s.mutable_render()->set_integrator(v1::INTEGRATOR_AUTO);
  // The plan stage alone: geometry built (no BVH), nothing solved.
  const SceneGeometry geometry = buildSceneGeometry(s, ".", 0.0, 0.0);
  const RenderPlan plan = planFrame(s, 0, summarizeGeometry(s, geometry));
  EXPECT_EQ(plan.integrator, IntegratorKind::kHybrid);
  EXPECT_TRUE(plan.cheapRadiosity);
  bool estimated = false;
  for (const auto& n : plan.notes)
    estimated |= n.find("estimated, not solved") != std::string::npos &&
                 n.find("patches") != std::string::npos;
  EXPECT_TRUE(estimated);
  // The same decision as the render's.
  EXPECT_EQ(prepareFrame(s, ".", 0)->plan().integrator, plan.integrator);
  EXPECT_EQ(plan.gatherBounces, 0u);
  // From kAutoGatherMinSamples it gathers one traced diffuse bounce before reading the solution.
  s.mutable_render()->set_samples_per_pixel(kAutoGatherMinSamples - 1);
  EXPECT_EQ(planFrame(s, 0, summarizeGeometry(s, geometry)).gatherBounces, 0u);
  s.mutable_render()->set_samples_per_pixel(kAutoGatherMinSamples);
  const RenderPlan gathering = planFrame(s, 0, summarizeGeometry(s, geometry));
  EXPECT_EQ(gathering.integrator, IntegratorKind::kHybrid);
  EXPECT_TRUE(gathering.cheapRadiosity);
  EXPECT_EQ(gathering.gatherBounces, 1u);
  // An explicit hybrid keeps reading the solution at the first diffuse hit.
  s.mutable_render()->set_integrator(v1::INTEGRATOR_HYBRID);
  EXPECT_EQ(planFrame(s, 0, summarizeGeometry(s, geometry)).gatherBounces, 0u);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_AUTO);
  // Above kAutoHybridMaxSamples auto takes the path tracer, and plans no solve.
  s.mutable_render()->set_samples_per_pixel(kAutoHybridMaxSamples + 1);
  const RenderPlan many = planFrame(s, 0, summarizeGeometry(s, geometry));
  EXPECT_EQ(many.integrator, IntegratorKind::kPath);
  EXPECT_FALSE(many.radiosity);
}

TEST(Plan, OutputCarriesOnlyTheChannelsAskedFor) {
  v1::Scene s = baseScene();
  EXPECT_EQ(outputChannels(s), (std::vector<std::string>{"R", "G", "B", "A"}));
  s.mutable_render()->mutable_output()->add_channels("depth");
  s.mutable_render()->mutable_output()->add_channels("samples");
  EXPECT_EQ(outputChannels(s), (std::vector<std::string>{"R", "G", "B", "A", "Z", "samples.Y"}));
  PreparedFrame f(s, ".", 0);
  ImageBuffer img = renderFrame(f, 16);
  EXPECT_EQ(img.channels.size(), 6u);
  EXPECT_FLOAT_EQ(img.at(8, 8, 5), 4.0f);  // samples per pixel
}

TEST(Plan, AdaptiveSubdivisionTracesMoreWhereThePixelIsNoisy) {
  v1::Scene s = baseScene();
  auto* r = s.add_lights()->mutable_rect();  // a soft shadow: noisy penumbra pixels
  *r->mutable_corner() = vec(-1, 2, -1);
  *r->mutable_edge1() = vec(2, 0, 0);
  *r->mutable_edge2() = vec(0, 0, 2);
  *r->mutable_radiance() = rgb(3, 3, 3);
  s.mutable_render()->set_samples_per_pixel(16);
  s.mutable_render()->set_adaptive_threshold(0.01);
  s.mutable_render()->set_adaptive_max_samples(128);
  s.mutable_render()->mutable_output()->add_channels("samples");
  PreparedFrame f(s, ".", 0);
  ImageBuffer img = renderFrame(f, 16);
  int iS = img.channelIndex("samples.Y");
  float lo = 1e9f, hi = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      float n = img.at(x, y, iS);
      EXPECT_EQ(static_cast<int>(n) % 16, 0);  // whole jittered sets
      lo = std::min(lo, n);
      hi = std::max(hi, n);
    }
  EXPECT_EQ(lo, 16);   // the flat background needs no more
  EXPECT_EQ(hi, 128);  // the penumbra reaches the cap
}

}  // namespace
}  // namespace tessera
