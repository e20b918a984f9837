// Wood, marble and checker: the analytic harmonic functions the seed describes, perturbed only
// where asked, and the filtered checker equal to the exact box average.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "renderer/textures/checker_texture.h"
#include "renderer/textures/marble_texture.h"
#include "renderer/textures/wood_texture.h"
#include "tests/textures/test_random.h"

namespace tessera::textures {
namespace {

using testing::TestRandom;
constexpr float kPi = std::numbers::pi_v<float>;

TEST(WoodTexture, UnperturbedRingsAreASineOfTheRadiusOnly) {
  WoodParameters parameters;
  parameters.noiseAmplitude = 0.0f;
  parameters.ringsPerUnit = 3.0f;
  const WoodTexture wood(parameters);
  TestRandom random(1);
  for (int i = 0; i < 1000; ++i) {
    const Imath::V3f p(random.uniform(-2, 2), random.uniform(-2, 2), random.uniform(-2, 2));
    const float r = std::sqrt(p.x * p.x + p.y * p.y);
    ASSERT_NEAR(wood.ringWeight(p), 0.5f + 0.5f * std::sin(2 * kPi * 3.0f * r), 1e-5f);
    // Along the trunk (z) the rings do not change: a cut anywhere shows the same rings.
    ASSERT_NEAR(wood.ringWeight(p), wood.ringWeight(p + Imath::V3f(0, 0, 1.7f)), 1e-5f);
  }
}

TEST(WoodTexture, NoisePerturbsTheRingsWithinItsAmplitude) {
  WoodParameters parameters;
  parameters.noiseAmplitude = 0.04f;
  const WoodTexture wood(parameters);
  WoodParameters flatParameters = parameters;
  flatParameters.noiseAmplitude = 0.0f;
  const WoodTexture flat(flatParameters);
  TestRandom random(2);
  int differing = 0;
  const float maxPhaseShift = 2 * kPi * parameters.ringsPerUnit * parameters.noiseAmplitude * 1.05f;
  for (int i = 0; i < 2000; ++i) {
    const Imath::V3f p(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    const float w = wood.ringWeight(p), w0 = flat.ringWeight(p);
    ASSERT_GE(w, 0.0f);
    ASSERT_LE(w, 1.0f);
    // |0.5 sin(a + d) - 0.5 sin(a)| <= 0.5 |d|.
    ASSERT_LE(std::fabs(w - w0), 0.5f * maxPhaseShift + 1e-5f);
    if (std::fabs(w - w0) > 1e-3f) ++differing;
    const Imath::C3f c = wood.evaluate(p);
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(c[k], std::min(parameters.earlyWood[k], parameters.lateWood[k]) - 1e-6f);
      ASSERT_LE(c[k], std::max(parameters.earlyWood[k], parameters.lateWood[k]) + 1e-6f);
    }
  }
  EXPECT_GT(differing, 1000);
}

TEST(MarbleTexture, UnperturbedVeinsAreASineOfXAndTurbulenceShiftsThem) {
  MarbleParameters parameters;
  parameters.turbulenceAmplitude = 0.0f;
  parameters.stripesPerUnit = 1.5f;
  const MarbleTexture flat(parameters);
  parameters.turbulenceAmplitude = 3.0f;
  const MarbleTexture marble(parameters);
  const MarbleTexture sameSeed(parameters);
  TestRandom random(3);
  int differing = 0;
  for (int i = 0; i < 2000; ++i) {
    const Imath::V3f p(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    ASSERT_NEAR(flat.veinWeight(p), 0.5f + 0.5f * std::sin(2 * kPi * 1.5f * p.x), 1e-5f);
    const float w = marble.veinWeight(p);
    ASSERT_GE(w, 0.0f);
    ASSERT_LE(w, 1.0f);
    ASSERT_EQ(w, sameSeed.veinWeight(p));
    if (std::fabs(w - flat.veinWeight(p)) > 1e-2f) ++differing;
  }
  EXPECT_GT(differing, 1000);
}

TEST(CheckerTexture, ParityOfTheSquaresIn2DAnd3D) {
  CheckerParameters parameters;
  parameters.squaresPerUnit = 4.0f;
  const CheckerTexture checker(parameters);
  EXPECT_EQ(checker.weight2D(0.1f, 0.1f), 0.0f);
  EXPECT_EQ(checker.weight2D(0.3f, 0.1f), 1.0f);
  EXPECT_EQ(checker.weight2D(0.3f, 0.3f), 0.0f);
  EXPECT_EQ(checker.weight2D(-0.1f, 0.1f), 1.0f);  // negative coordinates continue the pattern
  EXPECT_EQ(checker.weight3D({0.1f, 0.1f, 0.1f}), 0.0f);
  EXPECT_EQ(checker.weight3D({0.3f, 0.1f, 0.1f}), 1.0f);
  EXPECT_EQ(checker.weight3D({0.3f, 0.3f, 0.3f}), 1.0f);
  EXPECT_EQ(checker.weight3D({-0.1f, -0.1f, 0.1f}), 0.0f);
  const Imath::C3f odd = checker.evaluate2D(0.3f, 0.1f);
  EXPECT_EQ(odd, parameters.odd);
}

TEST(CheckerTexture, FilteredWeightIsTheExactBoxAverage) {
  CheckerParameters parameters;
  parameters.squaresPerUnit = 3.0f;
  const CheckerTexture checker(parameters);
  TestRandom random(8);
  for (int i = 0; i < 60; ++i) {
    const float s = random.uniform(-2, 2), t = random.uniform(-2, 2);
    const float ds = random.uniform(0.01f, 1.5f), dt = random.uniform(0.01f, 1.5f);
    // Midpoint rule on a fine grid over the box.
    const int n = 300;
    double sum = 0.0;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        sum += checker.weight2D(s - 0.5f * ds + ds * (a + 0.5f) / n,
                                t - 0.5f * dt + dt * (b + 0.5f) / n);
    ASSERT_NEAR(checker.filteredWeight2D(s, t, ds, dt), sum / (n * n), 4.0 / n)
        << s << " " << t << " " << ds << " " << dt;
  }
  // A footprint of whole periods averages to exactly one half: no aliasing at the horizon.
  EXPECT_NEAR(checker.filteredWeight2D(0.123f, 0.456f, 2.0f / 3.0f, 4.0f / 3.0f), 0.5f, 1e-6f);
  // No footprint: the unfiltered parity.
  EXPECT_EQ(checker.filteredWeight2D(0.4f, 0.1f, 0.0f, 0.0f), checker.weight2D(0.4f, 0.1f));
}

}  // namespace
}  // namespace tessera::textures
