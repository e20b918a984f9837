// The lights' densities against what their sample() draws: the density integrates to one over
// the light's solid angle, sample() reports the density pdf() gives at its point, and samples
// weighted by 1 / pdf() integrate regions of the light exactly (which they do only if pdf() is
// the density sample() draws from). Also which light a ray that hits an emitter found.
#include <gtest/gtest.h>

#include <random>

#include "renderer/prepared_frame.h"
#include "tests/renderer/light_quadrature.h"
#include "tests/renderer/planar_shapes.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

// A light seen from a shading point close to it, so that its zones' probabilities differ.
struct Case {
  const char* name;
  PlanarShape shape;
  bool twoSided;
  int zones;
  Vec3 p, n;
};

std::vector<Case> planarCases() {
  const Vec3 up = Vec3(0.3f, 1, 0.2f).normalized();
  return {
      {"parallelogram",
       parallelogramShape({-1, 2, 3}, {2, 0, 0.3f}, {0.2f, 0, 2}),
       false,
       16,
       {0.3f, 0.5f, 2.5f},
       up},
      {"parallelogram, 1 zone",
       parallelogramShape({-1, 2, 3}, {2, 0, 0.3f}, {0.2f, 0, 2}),
       false,
       1,
       {0.3f, 0.5f, 2.5f},
       up},
      {"parallelogram, 64 zones",
       parallelogramShape({-1, 2, 3}, {2, 0, 0.3f}, {0.2f, 0, 2}),
       false,
       64,
       {-0.8f, 1.2f, 2.4f},
       up},
      {"two-sided rectangle from its back",
       parallelogramShape({-1, 2, 3}, {2, 0, 0}, {0, 0, 2}),
       true,
       16,
       {0.6f, 2.8f, 3.3f},
       Vec3(0, -1, 0.3f).normalized()},
      {"disk", diskShape({0, 2, 4}, {0, -1, 0.2f}, 1), false, 16, {0.5f, 0.3f, 3.2f}, up},
      {"triangle",
       triangleShape({-1, 2, 3}, {1, 2, 3.5f}, {0.2f, 2.2f, 5}),
       false,
       9,
       {0.4f, 1.1f, 3.1f},
       up},
  };
}

TEST(LightPdf, AreaLightDensityIntegratesToOneOverItsSolidAngle) {
  for (const Case& c : planarCases()) {
    AreaLight light(c.shape, Color(1, 1, 1), c.twoSided, c.zones);
    double integral = integrateOverPlanarLight(
        c.shape, c.twoSided, c.p,
        [&](const Vec3& q, const Vec3&) { return light.pdf(c.p, c.n, q); });
    EXPECT_NEAR(integral, 1.0, 5e-3) << c.name;
  }
}

TEST(LightPdf, AreaLightSamplesReportTheDensityPdfGivesAtTheirPoint) {
  for (const Case& c : planarCases()) {
    AreaLight light(c.shape, Color(1, 1, 1), c.twoSided, c.zones);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    int samples = 0, agree = 0;
    for (int i = 0; i < 20000; ++i) {
      auto ls = light.sample(c.p, c.n, uni(rng), Vec2(uni(rng), uni(rng)));
      if (!ls) continue;
      ++samples;
      float pdf = light.pdf(c.p, c.n, ls->point);
      if (std::fabs(pdf - ls->pdf) <= 1e-3f * ls->pdf) ++agree;
      // And the contribution is Le / pdf in solid angle (Le = 1).
      EXPECT_NEAR(ls->contribution.x * ls->pdf, 1.0f, 1e-3f) << c.name;
    }
    EXPECT_EQ(samples, 20000) << c.name;  // the shading point sees all of the light
    // Points within rounding of a zone boundary may map back to the neighbouring zone.
    EXPECT_GE(agree, samples - samples / 1000) << c.name;
  }
}

TEST(LightPdf, AreaLightSamplesWeightedByOneOverPdfIntegrateRegionsOfTheLight) {
  // E[g(q) / pdf(q)] over sample()'s points is the integral of g over solid angle only when
  // pdf() is sample()'s density; regions that cut across zones unevenly show any mismatch.
  for (const Case& c : planarCases()) {
    AreaLight light(c.shape, Color(1, 1, 1), c.twoSided, c.zones);
    const Vec3 mid =
        c.shape.kind == PlanarShape::Kind::kDisk ? c.shape.a : c.shape.pointAt(Vec2(0.4f, 0.45f));
    auto region = [&](int k, const Vec3& q) {
      switch (k) {
        case 0:
          return true;
        case 1:
          return q.x < mid.x + 0.1f;
        case 2:
          return q.z < mid.z - 0.15f;
        default:
          return q.x > mid.x - 0.2f && q.z > mid.z + 0.1f;
      }
    };
    const int n = 200000;
    double sums[4] = {0, 0, 0, 0};
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    for (int i = 0; i < n; ++i) {
      auto ls = light.sample(c.p, c.n, uni(rng), Vec2(uni(rng), uni(rng)));
      if (!ls) continue;
      float pdf = light.pdf(c.p, c.n, ls->point);
      ASSERT_GT(pdf, 0) << c.name;
      for (int k = 0; k < 4; ++k)
        if (region(k, ls->point)) sums[k] += 1.0 / pdf;
    }
    for (int k = 0; k < 4; ++k) {
      double ref = integrateOverPlanarLight(
          c.shape, c.twoSided, c.p,
          [&](const Vec3& q, const Vec3&) { return region(k, q) ? 1.0 : 0.0; });
      ASSERT_GT(ref, 0) << c.name << " region " << k;
      EXPECT_NEAR(sums[k] / n, ref, 0.015 * ref) << c.name << " region " << k;
    }
  }
}

TEST(LightPdf, OneSidedAreaLightHasNoDensityBehindIt) {
  const PlanarShape s = parallelogramShape({-1, 2, 3}, {2, 0, 0}, {0, 0, 2});
  AreaLight light(s, Color(1, 1, 1), false, 16);
  const Vec3 above(0, 3, 4), n(0, -1, 0);
  EXPECT_EQ(light.pdf(above, n, s.pointAt(Vec2(0.5f, 0.5f))), 0.0f);
  EXPECT_FALSE(light.sample(above, n, 0.5f, Vec2(0.5f, 0.5f)));
  EXPECT_GT(AreaLight(s, Color(1, 1, 1), true, 16).pdf(above, n, s.pointAt(Vec2(0.5f, 0.5f))),
            0.0f);
}

TEST(LightPdf, SphereLightDensityIsItsConesAndIntegratesToOne) {
  const Vec3 centre(0, 2, 4), p(0.3f, 0.2f, 3), n(0, 1, 0);
  const float r = 0.7f;
  SphereLight light(centre, r, Color(1, 1, 1));
  double integral = integrateOverSphereLight(
      centre, r, p, [&](const Vec3& q, const Vec3&) { return light.pdf(p, n, q); });
  EXPECT_NEAR(integral, 1.0, 1e-3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  for (int i = 0; i < 1000; ++i) {
    auto ls = light.sample(p, n, 0, Vec2(uni(rng), uni(rng)));
    ASSERT_TRUE(ls);
    EXPECT_NEAR(light.pdf(p, n, ls->point), ls->pdf, 1e-4f * ls->pdf);
    EXPECT_NEAR((ls->point - centre).length(), r, 1e-4f);
  }
  // From inside (or on) the sphere nothing is sampled, and the density is zero.
  EXPECT_EQ(light.pdf(centre, n, centre + Vec3(0, r, 0)), 0.0f);
}

TEST(LightPdf, HitEmittersMapToTheLightsThatSampleThem) {
  v1::Scene s;
  setCamera(s, vec(0, 1, -3), vec(0, 0, 0), 1, 1, 30);
  addDiffuse(s, "floor", 0.5);
  auto* glow = s.add_materials();
  glow->set_name("glow");
  *glow->mutable_emission() = rgb(2, 2, 2);
  addQuad(s, "floor", vec(-5, 0, -5), vec(0, 0, 10), vec(10, 0, 0));  // object 0: no light
  addQuad(s, "glow", vec(-1, 2, 3), vec(2, 0, 0), vec(0, 0, 2));      // 1: one parallelogram
  auto* tri = s.add_objects();                                        // 2: one triangle
  tri->set_name("tri");
  tri->set_material("glow");
  for (auto v : {vec(3, 2, 3), vec(4, 2, 3), vec(3.5, 2, 4)})
    *tri->mutable_polygon()->add_vertices() = v;
  addSphere(s, "glow", vec(-3, 2, 4), 0.5);  // 3: a sphere light
  auto* moving = addQuad(s, "glow", vec(-1, 3, 6), vec(2, 0, 0), vec(0, 0, 2));  // 4
  auto* k0 = moving->mutable_animation()->add_keyframes();
  k0->set_time(0);
  auto* k1 = moving->mutable_animation()->add_keyframes();
  k1->set_time(1);
  *k1->mutable_transform()->mutable_translate() = vec(1, 0, 0);
  s.mutable_timeline()->set_fps(1);
  s.mutable_timeline()->set_shutter_open(0);
  s.mutable_timeline()->set_shutter_close(0.5);
  auto* rect = s.add_lights()->mutable_rect();  // light 0, object 5
  *rect->mutable_corner() = vec(-1, 4, 0);
  *rect->mutable_edge1() = vec(1, 0, 0);
  *rect->mutable_edge2() = vec(0, 0, 1);
  *rect->mutable_radiance() = rgb(1, 1, 1);
  PreparedFrame frame(s, ".", 0);
  const SceneLights& lights = frame.build().lights;
  ASSERT_EQ(frame.lights().size(), 5u);  // rect, quad, triangle, moving quad, sphere
  EXPECT_EQ(lights.lightAt(0, 0), -1);
  EXPECT_EQ(lights.lightAt(0, 1), -1);
  EXPECT_EQ(lights.lightAt(1, 0), 1);
  EXPECT_EQ(lights.lightAt(1, 1), 1);
  EXPECT_EQ(lights.lightAt(2, 0), 2);
  EXPECT_EQ(lights.lightAt(3, 0), 4);
  // The moving quad's light is sampled at shutter open; rays find it elsewhere.
  EXPECT_EQ(lights.lightAt(4, 0), -1);
  EXPECT_FALSE(frame.lights()[3]->foundByRays());
  EXPECT_EQ(lights.lightAt(5, 0), 0);
  EXPECT_EQ(lights.lightAt(5, 1), 0);
  EXPECT_EQ(lights.lightAt(6, 0), -1);  // no such object
  for (int i : {0, 1, 2, 4}) EXPECT_TRUE(frame.lights()[i]->foundByRays()) << i;
}

}  // namespace
}  // namespace tessera
