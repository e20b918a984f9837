// Parametric mappings: known (u, v) land on the expected surface points (the seed's cylinder
// example), parameterize inverts surfacePoint, tangents are the derivatives of surfacePoint,
// and pixel footprints project to (s, t) through them.
#include "renderer/textures/texture_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "renderer/textures/texture_error.h"
#include "renderer/textures/texture_mappings.h"
#include "tests/textures/test_random.h"

namespace tessera::textures {
namespace {

using testing::TestRandom;
constexpr float kPi = std::numbers::pi_v<float>;

void expectNear(const Imath::V3f& a, const Imath::V3f& b, float tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

// Central differences of surfacePoint must match the analytic tangents.
void expectTangentsAreDerivatives(const TextureMapping& mapping, const Imath::V2f& uv) {
  const float h = 1e-3f;
  const SurfaceParameterization at = mapping.parameterize(mapping.surfacePoint(uv));
  const Imath::V3f du =
      (mapping.surfacePoint(uv + Imath::V2f(h, 0)) - mapping.surfacePoint(uv - Imath::V2f(h, 0))) /
      (2 * h);
  const Imath::V3f dv =
      (mapping.surfacePoint(uv + Imath::V2f(0, h)) - mapping.surfacePoint(uv - Imath::V2f(0, h))) /
      (2 * h);
  expectNear(at.dPdu, du, 2e-3f);
  expectNear(at.dPdv, dv, 2e-3f);
}

TEST(CylindricalMapping, HearnBakerQuarterCylinderExample) {
  // x = r cos u, y = r sin u, z = v with u = (pi/2) s, v = t: the unit texture square covers
  // the quarter cylinder from the x axis to the y axis, height 0..1.
  const float r = 2.0f;
  const CylindricalMapping cylinder(MappingFrame{}, r);
  const LinearTextureMap quarter{kPi / 2, 0.0f, 1.0f, 0.0f};
  auto at = [&](float s, float t) { return cylinder.surfacePoint(quarter.toSurface({s, t})); };
  expectNear(at(0, 0), {r, 0, 0}, 1e-6f);
  expectNear(at(1, 0), {0, r, 0}, 1e-6f);
  expectNear(at(0, 1), {r, 0, 1}, 1e-6f);
  expectNear(at(1, 1), {0, r, 1}, 1e-6f);
  expectNear(at(0.5f, 0.25f), {r * std::cos(kPi / 4), r * std::sin(kPi / 4), 0.25f}, 1e-6f);
  // And back: the point (r cos 30deg, r sin 30deg, 0.75) has s = 1/3, t = 0.75.
  const Imath::V3f p(r * std::cos(kPi / 6), r * std::sin(kPi / 6), 0.75f);
  const TextureCoordinates st =
      toTextureCoordinates(cylinder.parameterize(p), quarter, Imath::V3f(0.0f), Imath::V3f(0.0f));
  EXPECT_NEAR(st.st.x, 1.0f / 3.0f, 1e-6f);
  EXPECT_NEAR(st.st.y, 0.75f, 1e-6f);
  // Along s the surface moves r pi/2 per unit of s, tangentially.
  expectNear(st.dPds, Imath::V3f(-std::sin(kPi / 6), std::cos(kPi / 6), 0) * (r * kPi / 2), 1e-5f);
  expectNear(st.dPdt, {0, 0, 1}, 1e-6f);
}

TEST(CylindricalMapping, ArbitraryFrameRoundTripsAndHasDerivativeTangents) {
  const MappingFrame frame = MappingFrame::fromAxis({1, 2, 3}, {0, 2, 0}, {1, 1, 0});
  const CylindricalMapping cylinder(frame, 0.5f);
  // The reference direction, made orthogonal to the axis, is u = 0.
  expectNear(cylinder.surfacePoint({0, 0}), {1.5f, 2, 3}, 1e-6f);
  TestRandom random(1);
  for (int i = 0; i < 100; ++i) {
    const Imath::V2f uv(random.uniform(0.01f, 2 * kPi - 0.01f), random.uniform(-3, 3));
    const SurfaceParameterization back = cylinder.parameterize(cylinder.surfacePoint(uv));
    EXPECT_NEAR(back.uv.x, uv.x, 1e-4f);
    EXPECT_NEAR(back.uv.y, uv.y, 1e-4f);
    expectTangentsAreDerivatives(cylinder, uv);
  }
}

TEST(SphericalMapping, PolesEquatorAndRoundTrip) {
  const SphericalMapping sphere(MappingFrame{}, 3.0f);
  expectNear(sphere.surfacePoint({0, 0}), {0, 0, 3}, 1e-6f);
  expectNear(sphere.surfacePoint({0, kPi}), {0, 0, -3}, 1e-5f);
  expectNear(sphere.surfacePoint({kPi / 2, kPi / 2}), {0, 3, 0}, 1e-5f);
  TestRandom random(2);
  for (int i = 0; i < 100; ++i) {
    const Imath::V2f uv(random.uniform(0.01f, 2 * kPi - 0.01f), random.uniform(0.05f, kPi - 0.05f));
    const SurfaceParameterization back = sphere.parameterize(sphere.surfacePoint(uv));
    EXPECT_NEAR(back.uv.x, uv.x, 1e-4f);
    EXPECT_NEAR(back.uv.y, uv.y, 1e-4f);
    expectTangentsAreDerivatives(sphere, uv);
  }
}

TEST(PlanarMapping, ProjectsAlongTheAxis) {
  const PlanarMapping plane(MappingFrame::fromAxis({0, 1, 0}, {0, 1, 0}, {1, 0, 0}));
  // Frame: x = (1,0,0), z = (0,1,0), y = z x x = (0,0,-1).
  const SurfaceParameterization p = plane.parameterize({2, 5, -3});
  EXPECT_NEAR(p.uv.x, 2, 1e-6f);
  EXPECT_NEAR(p.uv.y, 3, 1e-6f);  // height above the plane is projected away
  expectNear(plane.surfacePoint({2, 3}), {2, 1, -3}, 1e-6f);
  expectTangentsAreDerivatives(plane, {0.3f, -0.7f});
}

TEST(MappingFrame, RejectsAReferenceParallelToTheAxis) {
  try {
    MappingFrame::fromAxis({0, 0, 0}, {0, 0, 1}, {0, 0, 2});
    FAIL() << "expected TextureError";
  } catch (const TextureError& e) {
    EXPECT_NE(std::string(e.what()).find("parallel"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MappingFrame::fromAxis({0, 0, 0}, {0, 0, 0}, {1, 0, 0}), TextureError);
}

TEST(TriangleUvMapping, TangentsReproduceThePositionsFromTheUvs) {
  const UvTriangle tri{{Imath::V3f(0, 0, 0), Imath::V3f(2, 0, 1), Imath::V3f(0, 3, 0)},
                       {Imath::V2f(0.1f, 0.2f), Imath::V2f(0.9f, 0.3f), Imath::V2f(0.2f, 0.8f)}};
  TestRandom random(3);
  for (int i = 0; i < 50; ++i) {
    float b1 = random.uniform(), b2 = random.uniform();
    if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
    const SurfaceParameterization s = parameterizeTriangle(tri, b1, b2);
    const Imath::V3f p =
        tri.positions[0] * (1 - b1 - b2) + tri.positions[1] * b1 + tri.positions[2] * b2;
    // P is affine in (u, v) on a triangle: P = P0 + dPdu (u - u0) + dPdv (v - v0).
    const Imath::V3f fromUv =
        tri.positions[0] + s.dPdu * (s.uv.x - tri.uvs[0].x) + s.dPdv * (s.uv.y - tri.uvs[0].y);
    expectNear(fromUv, p, 1e-5f);
  }
  // Degenerate uvs still give an orthonormal frame around the triangle's normal.
  const UvTriangle flat{tri.positions,
                        {Imath::V2f(0.5f, 0.5f), Imath::V2f(0.5f, 0.5f), Imath::V2f(0.5f, 0.5f)}};
  const SurfaceParameterization d = parameterizeTriangle(flat, 0.2f, 0.3f);
  EXPECT_NEAR(d.dPdu.length(), 1.0f, 1e-5f);
  EXPECT_NEAR(d.dPdu.dot(d.dPdv), 0.0f, 1e-5f);
  const Imath::V3f n =
      (tri.positions[1] - tri.positions[0]).cross(tri.positions[2] - tri.positions[0]);
  EXPECT_NEAR(d.dPdu.dot(n), 0.0f, 1e-5f);
}

TEST(TextureFootprint, PixelDifferentialsProjectOntoTheTangentPlane) {
  // Plane z = 0 with (u, v) = (x, y); linear map u = 2 s, v = 0.5 t.
  const SurfaceParameterization plane{{1, 1}, {1, 0, 0}, {0, 1, 0}};
  const LinearTextureMap map{2.0f, 0.0f, 0.5f, 0.0f};
  // A step in x moves 0.01 along x (and 0.3 along the normal, which must be ignored);
  // a step in y moves 0.02 along x and 0.04 along y.
  const TextureCoordinates c =
      toTextureCoordinates(plane, map, {0.01f, 0.0f, 0.3f}, {0.02f, 0.04f, 0.0f});
  EXPECT_NEAR(c.st.x, 0.5f, 1e-6f);
  EXPECT_NEAR(c.st.y, 2.0f, 1e-6f);
  EXPECT_NEAR(c.footprint.dsdx, 0.005f, 1e-7f);
  EXPECT_NEAR(c.footprint.dtdx, 0.0f, 1e-7f);
  EXPECT_NEAR(c.footprint.dsdy, 0.01f, 1e-7f);
  EXPECT_NEAR(c.footprint.dtdy, 0.08f, 1e-7f);
  // Non-orthogonal tangents: dPdx = a dPdu + b dPdv is recovered exactly.
  const SurfaceParameterization skew{{0, 0}, {1, 0, 0}, {1, 1, 0}};
  const TextureCoordinates k =
      toTextureCoordinates(skew, {}, {0.3f + 0.5f, 0.5f, 0.0f}, Imath::V3f(0.0f));
  EXPECT_NEAR(k.footprint.dsdx, 0.3f, 1e-6f);
  EXPECT_NEAR(k.footprint.dtdx, 0.5f, 1e-6f);
  // Degenerate tangents give no footprint rather than NaN.
  const TextureCoordinates z =
      toTextureCoordinates({{0, 0}, {0, 0, 0}, {0, 1, 0}}, {}, {1, 1, 1}, {1, 1, 1});
  EXPECT_EQ(z.footprint.dsdx, 0.0f);
  EXPECT_EQ(z.footprint.dtdy, 0.0f);
}

}  // namespace
}  // namespace tessera::textures
