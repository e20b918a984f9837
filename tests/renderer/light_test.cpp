// Area lights against analytic irradiance, and the zones' stratification.
#include <gtest/gtest.h>

#include "renderer/prepared_frame.h"
#include "renderer/tile_renderer.h"
#include "tests/renderer/planar_shapes.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

v1::Scene diskOverFloor(double radius, double height, double L, double rho) {
  v1::Scene s;
  setCamera(s, vec(0, 0.001, 0), vec(0, -1, 0), 1, 1, 0.01);
  *s.mutable_camera()->mutable_up() = vec(0, 0, 1);
  s.mutable_camera()->mutable_position()->set_y(height * 0.5);
  addDiffuse(s, "floor", rho);
  addQuad(s, "floor", vec(-50, 0, -50), vec(0, 0, 100), vec(100, 0, 0));
  auto* l = s.add_lights();
  auto* d = l->mutable_disk();
  *d->mutable_center() = vec(0, height, 0);
  *d->mutable_normal() = vec(0, -1, 0);
  d->set_radius(radius);
  *d->mutable_radiance() = rgb(L, L, L);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_DISTRIBUTED);
  return s;
}

TEST(AreaLight, DiskIrradianceOnTheAxisIsAnalytic) {
  // E = pi L a^2 / (a^2 + h^2) on the axis, facing the disk.
  for (auto [a, h] : {std::pair{0.5, 1.0}, std::pair{2.0, 0.5}, std::pair{0.1, 3.0}}) {
    v1::Scene s = diskOverFloor(a, h, 2.0, 0.5);
    PreparedFrame frame(s, ".", 0);
    ASSERT_EQ(frame.lights().size(), 1u);
    const Light& light = *frame.lights()[0];
    Vec3 p(0, 0, 0), n(0, 1, 0);
    const int g = 64;
    double sum = 0;
    for (int i = 0; i < g * g; ++i) {
      float uz = (i + 0.5f) / (g * g);
      Vec2 u(((i * 7) % g + 0.5f) / g, ((i * 13) % g + 0.5f) / g);
      auto ls = light.sample(p, n, uz, u);
      if (ls) sum += ls->contribution.x * std::max(0.0f, ls->wi.dot(n));
    }
    double E = sum / (g * g);
    double expected = M_PI * 2.0 * a * a / (a * a + h * h);
    EXPECT_NEAR(E, expected, 0.01 * expected) << "a " << a << " h " << h;
  }
}

TEST(AreaLight, RenderedDiffuseFloorUnderADiskMatchesRhoEOverPi) {
  const double a = 0.5, h = 1.0, L = 2.0, rho = 0.5;
  v1::Scene s = diskOverFloor(a, h, L, rho);
  s.mutable_render()->set_samples_per_pixel(4096);
  PreparedFrame frame(s, ".", 0);
  ImageBuffer img = renderRect(frame, {0, 0, 1, 1});
  double expected = rho / M_PI * (M_PI * L * a * a / (a * a + h * h));
  EXPECT_NEAR(img.at(0, 0, 0), expected, 0.01 * expected);
}

TEST(AreaLight, RectangleIrradianceMatchesNumericalIntegration) {
  // A tilted, off-axis rectangle: the zone-weighted estimator against brute-force quadrature.
  v1::Scene s;
  setCamera(s, vec(0, 1, -3), vec(0, 0, 0), 1, 1, 30);
  auto* l = s.add_lights();
  auto* r = l->mutable_rect();
  *r->mutable_corner() = vec(0.3, 1.2, -0.4);
  *r->mutable_edge1() = vec(0.8, 0.2, 0);
  *r->mutable_edge2() = vec(0, 0.1, 0.6);
  *r->mutable_radiance() = rgb(1, 1, 1);
  r->set_two_sided(true);
  PreparedFrame frame(s, ".", 0);
  const Light& light = *frame.lights()[0];
  Vec3 p(0, 0, 0), n(0, 1, 0);
  Vec3 c(0.3f, 1.2f, -0.4f), e1(0.8f, 0.2f, 0), e2(0, 0.1f, 0.6f);
  Vec3 ln = e1.cross(e2).normalized();
  float area = e1.cross(e2).length();
  double ref = 0;
  const int q = 400;
  for (int i = 0; i < q; ++i)
    for (int j = 0; j < q; ++j) {
      Vec3 x = c + e1 * ((i + 0.5f) / q) + e2 * ((j + 0.5f) / q);
      Vec3 d = x - p;
      float d2 = d.length2();
      Vec3 w = d / std::sqrt(d2);
      ref += std::max(0.0f, w.dot(n)) * std::fabs(w.dot(ln)) / d2 * area / (q * q);
    }
  const int g = 64;
  double sum = 0;
  for (int i = 0; i < g * g; ++i) {
    auto ls = light.sample(p, n, (i + 0.5f) / (g * g),
                           Vec2(((i * 7) % g + 0.5f) / g, ((i * 13) % g + 0.5f) / g));
    if (ls) sum += ls->contribution.x * std::max(0.0f, ls->wi.dot(n));
  }
  EXPECT_NEAR(sum / (g * g), ref, 0.01 * ref);
}

TEST(AreaLight, PenumbraIsPartialShadow) {
  // A blocker between a rectangle light and the floor: points under the blocker's edge see
  // part of the light (0 < E < unblocked E).
  v1::Scene s = diskOverFloor(0.5, 2.0, 1.0, 0.5);
  addDiffuse(s, "blocker", 0.5);
  addQuad(s, "blocker", vec(0, 1, -5), vec(10, 0, 0), vec(0, 0, 10));
  PreparedFrame frame(s, ".", 0);
  const Light& light = *frame.lights()[0];
  auto irradiance = [&](float x, bool shadows = true) {
    Vec3 p(x, 0, 0), n(0, 1, 0);
    double sum = 0;
    const int g = 32;
    for (int i = 0; i < g * g; ++i) {
      auto ls = light.sample(p, n, (i + 0.5f) / (g * g),
                             Vec2(((i * 7) % g + 0.5f) / g, ((i * 13) % g + 0.5f) / g));
      if (ls && !(shadows && frame.occluded(p, n, ls->wi, ls->distance, 0)))
        sum += ls->contribution.x * ls->wi.dot(n);
    }
    return sum / (g * g);
  };
  double lit = irradiance(-1.0f), unlit = irradiance(-1.0f, false);
  double shadow = irradiance(1.0f), edge = irradiance(0.0f), open = irradiance(0.0f, false);
  EXPECT_NEAR(lit, unlit, 1e-9);
  EXPECT_NEAR(shadow, 0, 1e-9);
  // Under the blocker's edge half the disk is hidden.
  EXPECT_NEAR(edge / open, 0.5, 0.05);
}

TEST(AreaLight, TwoTrianglesOfAQuadMergeIntoOneParallelogram) {
  // tinyobjloader's fan split of the quad (0, 1, 2, 3): (0, 1, 2) and (0, 2, 3).
  const Vec3 v0(0, 2, 0), v1(1, 2, 0), v2(1.5f, 2, 1), v3(0.5f, 2, 1);
  const auto quad = parallelogramOf(triangleShape(v0, v1, v2), triangleShape(v0, v2, v3));
  ASSERT_TRUE(quad);
  EXPECT_EQ(quad->kind, PlanarShape::Kind::kRectangle);
  EXPECT_NEAR(quad->area, 1.0f, 1e-6f);
  // Its corners are the quad's, in some order; the side that emits is kept.
  std::vector<Vec3> corners = {quad->a, quad->a + quad->b, quad->a + quad->c,
                               quad->a + quad->b + quad->c};
  for (const Vec3& v : {v0, v1, v2, v3}) {
    bool found = false;
    for (const Vec3& c : corners) found |= (c - v).length() < 1e-6f;
    EXPECT_TRUE(found) << v.x << " " << v.y << " " << v.z;
  }
  EXPECT_GT(quad->normal.dot(triangleShape(v0, v1, v2).normal), 0.999f);
  // A kite is not a parallelogram; neither are triangles facing apart or sharing one vertex.
  EXPECT_FALSE(
      parallelogramOf(triangleShape(v0, v1, v2), triangleShape(v0, v2, Vec3(0.2f, 2, 1.3f))));
  EXPECT_FALSE(parallelogramOf(triangleShape(v0, v1, v2), triangleShape(v0, v3, v2)));
  EXPECT_FALSE(parallelogramOf(triangleShape(v0, v1, v2), triangleShape(v0, Vec3(-1, 2, 0), v3)));
}

}  // namespace
}  // namespace tessera
