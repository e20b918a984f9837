// Bump mapping: no bump leaves the normal alone; a sine height field reproduces the analytic
// normal of the displaced surface; bumps rise along N whatever the parameterization's
// handedness. Tangent-space normal maps decode in the (T, B, N) frame.
#include "renderer/textures/bump_mapping.h"

#include <gtest/gtest.h>

#include <cmath>

#include "renderer/textures/grain_field.h"
#include "renderer/textures/normal_map.h"
#include "renderer/textures/tangent_frame.h"
#include "tests/textures/test_random.h"

namespace tessera::textures {
namespace {

using testing::TestRandom;

TEST(BumpMapping, ZeroBumpLeavesNormalsUnchanged) {
  TestRandom random(1);
  for (int i = 0; i < 100; ++i) {
    const Imath::V3f n =
        Imath::V3f(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1))
            .normalized();
    const TangentFrame frame = TangentFrame::fromNormalAndGrain(n, {1, 2, 3});
    const Imath::V3f bumped = bumpNormal(n, frame.t * 2.0f, frame.b * 0.5f, {0.0f, 0.0f});
    EXPECT_EQ(bumped, n);
    // A constant height also has zero finite-difference gradient.
    const HeightGradient g =
        heightGradient([](float, float) { return 0.7f; }, 0.3f, 0.4f, 0.01f, 0.01f);
    EXPECT_EQ(bumpNormal(n, frame.t, frame.b, g), n);
  }
}

// The plane z = 0 parameterized as P(u, v) = (a u, b v, 0) and displaced by
// h(u) = A sin(k u) along +z has, in x = a u, the height A sin(k x / a), so its exact normal
// is normalize(-(A k / a) cos(k u), 0, 1).
void checkSineField(float a, float b, bool mirrored) {
  const float amplitude = 0.05f, k = 6.0f;
  auto height = [&](float u, float) { return amplitude * std::sin(k * u); };
  const Imath::V3f n(0, 0, 1);
  Imath::V3f dPdu(a, 0, 0), dPdv(0, b, 0);
  if (mirrored) dPdv = -dPdv;  // P_u x P_v now points along -n
  for (int i = 0; i < 200; ++i) {
    const float u = 0.013f * static_cast<float>(i);
    // Step of one pixel's footprint in u, here 1/500 of a unit.
    const HeightGradient g = heightGradient(height, u, 0.5f, 0.002f, 0.002f);
    const Imath::V3f bumped = bumpNormal(n, dPdu, dPdv, g);
    const Imath::V3f exact = Imath::V3f(-amplitude * k / a * std::cos(k * u), 0, 1).normalized();
    ASSERT_LT((bumped - exact).length(), 0.01f) << "u " << u << " a " << a << " b " << b;
    ASSERT_NEAR(bumped.length(), 1.0f, 1e-5f);
  }
}

TEST(BumpMapping, SineHeightFieldMatchesTheAnalyticNormal) {
  checkSineField(1.0f, 1.0f, false);
}

TEST(BumpMapping, SineHeightFieldWithScaledTangents) {
  checkSineField(2.0f, 0.5f, false);
}

TEST(BumpMapping, MirroredParameterizationStillRaisesAlongTheNormal) {
  checkSineField(1.5f, 1.0f, true);
}

TEST(BumpMapping, HeightRisingAlongUTiltsTheNormalBackwards) {
  // A ramp rising with u: the surface faces towards -u (and still towards +n).
  const Imath::V3f bumped = bumpNormal({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, HeightGradient{0.5f, 0.0f});
  EXPECT_LT(bumped.x, 0.0f);
  EXPECT_GT(bumped.z, 0.0f);
  EXPECT_NEAR(bumped.x / bumped.z, -0.5f, 1e-6f);
}

TEST(NormalMap, FlatTexelKeepsTheNormalAndTiltsFollowTheFrame) {
  const TangentFrame frame = TangentFrame::fromNormalAndGrain({0, 1, 0}, {1, 0.3f, 0});
  EXPECT_NEAR(frame.t.dot(frame.n), 0.0f, 1e-6f);
  EXPECT_NEAR(frame.t.x, 1.0f, 1e-6f);
  const Imath::V3f flat = applyNormalMap({0.5f, 0.5f, 1.0f}, frame);
  EXPECT_NEAR((flat - frame.n).length(), 0.0f, 1e-6f);
  // Encode a normal tilted 30 degrees towards T.
  const float s = std::sin(0.5236f), c = std::cos(0.5236f);
  const Imath::V3f tilted = applyNormalMap({0.5f * s + 0.5f, 0.5f, 0.5f * c + 0.5f}, frame);
  EXPECT_NEAR((tilted - (frame.t * s + frame.n * c)).length(), 0.0f, 1e-5f);
  // Green up versus green down: the B component changes sign.
  const Imath::V3f up = applyNormalMap({0.5f, 0.8f, 0.9f}, frame);
  const Imath::V3f down = applyNormalMap({0.5f, 0.8f, 0.9f}, frame, true);
  EXPECT_GT(up.dot(frame.b), 0.0f);
  EXPECT_NEAR(down.dot(frame.b), -up.dot(frame.b), 1e-6f);
  // A texel pointing below the surface is clamped to stay on the normal's side.
  EXPECT_GT(applyNormalMap({0.5f, 0.5f, 0.0f}, frame).dot(frame.n), 0.0f);
}

TEST(TangentFrame, GrainParallelToTheNormalFallsBackToAValidFrame) {
  const TangentFrame frame = TangentFrame::fromNormalAndGrain({0, 0, 2}, {0, 0, 1});
  EXPECT_NEAR(frame.t.length(), 1.0f, 1e-6f);
  EXPECT_NEAR(frame.t.dot(frame.n), 0.0f, 1e-6f);
  EXPECT_NEAR((frame.t.cross(frame.b) - frame.n).length(), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace tessera::textures

namespace tessera::textures {
namespace {

TEST(BumpMapping, SolidHeightFieldAgreesWithTheSurfaceParameterization) {
  // On the plane P(u, v) = (2u, v, 0) a solid field h(P) = A sin(k x) is the surface field
  // A sin(2 k u): both gradients must agree, and the normal must match the analytic one.
  const float amplitude = 0.03f, k = 5.0f;
  auto solid = [&](const Imath::V3f& p) { return amplitude * std::sin(k * p.x); };
  auto surface = [&](float u, float) { return amplitude * std::sin(2.0f * k * u); };
  for (int i = 0; i < 50; ++i) {
    const float u = 0.021f * static_cast<float>(i);
    const HeightGradient a =
        solidHeightGradient(solid, {2 * u, 0.3f, 0}, {2, 0, 0}, {0, 1, 0}, 1e-3f, 1e-3f);
    const HeightGradient b = heightGradient(surface, u, 0.3f, 1e-3f, 1e-3f);
    ASSERT_NEAR(a.du, b.du, 1e-3f * (1 + std::fabs(b.du)));
    ASSERT_NEAR(a.dv, 0.0f, 1e-5f);
    const Imath::V3f n = bumpNormal({0, 0, 1}, {2, 0, 0}, {0, 1, 0}, a);
    const Imath::V3f exact = Imath::V3f(-amplitude * k * std::cos(k * 2 * u), 0, 1).normalized();
    ASSERT_LT((n - exact).length(), 0.01f);
  }
}

}  // namespace
}  // namespace tessera::textures

namespace tessera::textures {
namespace {

TEST(GrainField, RadialGrainRunsAroundTheAxis) {
  const Imath::V3f center(1, 2, 0), axis(0, 0, 1);
  for (float angle : {0.0f, 0.7f, 2.0f, 4.5f}) {
    const Imath::V3f p = center + Imath::V3f(std::cos(angle), std::sin(angle), 0.3f) * 2.0f;
    const Imath::V3f grain = radialGrain(p, center, axis);
    EXPECT_NEAR(grain.dot(axis), 0.0f, 1e-5f);
    EXPECT_NEAR(grain.dot(Imath::V3f(std::cos(angle), std::sin(angle), 0)), 0.0f, 1e-5f);
    // Counter-clockwise about +z, as the right-hand rule says.
    EXPECT_NEAR(grain.normalized().dot(Imath::V3f(-std::sin(angle), std::cos(angle), 0)), 1.0f,
                1e-5f);
    // In the frame of a disk facing +z, T follows the circle.
    const TangentFrame frame = TangentFrame::fromNormalAndGrain(axis, grain);
    EXPECT_NEAR(frame.t.dot(grain.normalized()), 1.0f, 1e-5f);
  }
}

}  // namespace
}  // namespace tessera::textures
