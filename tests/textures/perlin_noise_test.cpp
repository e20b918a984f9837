// Improved Perlin noise: zero on the lattice, bounded, continuous, deterministic per seed.
#include "renderer/textures/perlin_noise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/textures/test_random.h"

namespace tessera::textures {
namespace {

using testing::TestRandom;

Imath::V3f randomPoint(TestRandom& random, float extent) {
  return {random.uniform(-extent, extent), random.uniform(-extent, extent),
          random.uniform(-extent, extent)};
}

TEST(PerlinNoise, IsZeroAtEveryLatticePoint) {
  const PerlinNoise noise(7);
  for (int x = -3; x <= 3; ++x)
    for (int y = -3; y <= 3; ++y)
      for (int z = -3; z <= 3; ++z)
        EXPECT_EQ(noise.noise(Imath::V3f(x, y, z)), 0.0f) << x << " " << y << " " << z;
}

TEST(PerlinNoise, StaysWithinItsRangeAndUsesIt) {
  const PerlinNoise noise(1);
  TestRandom random(11);
  float lo = 1e9f, hi = -1e9f;
  double sum = 0.0;
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    const float n = noise.noise(randomPoint(random, 50.0f));
    lo = std::min(lo, n);
    hi = std::max(hi, n);
    sum += n;
  }
  EXPECT_GE(lo, -1.05f);
  EXPECT_LE(hi, 1.05f);
  // It is not a near-constant function: it reaches well into both halves of the range...
  EXPECT_LT(lo, -0.6f);
  EXPECT_GT(hi, 0.6f);
  // ...and is centred on zero.
  EXPECT_NEAR(sum / count, 0.0, 0.01);
}

TEST(PerlinNoise, SmallStepsGiveSmallChangesIncludingAcrossCellBorders) {
  const PerlinNoise noise(3);
  TestRandom random(5);
  // The gradient of improved noise is bounded (by about 3 per unit); a jump anywhere,
  // in particular where a step crosses an integer cell border, would break this bound.
  const float step = 1e-3f;
  for (int i = 0; i < 20000; ++i) {
    Imath::V3f p = randomPoint(random, 20.0f);
    if (i % 2 == 0) p.x = std::round(p.x) - 0.5f * step;  // straddle a border in x
    const Imath::V3f direction = randomPoint(random, 1.0f).normalized();
    const float change = std::fabs(noise.noise(p + direction * step) - noise.noise(p));
    ASSERT_LE(change, 6.0f * step) << "at " << p.x << " " << p.y << " " << p.z;
  }
}

TEST(PerlinNoise, SameSeedSameValuesOtherSeedOtherValues) {
  const PerlinNoise a(42), b(42), c(43);
  TestRandom random(9);
  int differing = 0;
  for (int i = 0; i < 1000; ++i) {
    const Imath::V3f p = randomPoint(random, 10.0f);
    ASSERT_EQ(a.noise(p), b.noise(p));
    ASSERT_EQ(a.fbm(p, 4), b.fbm(p, 4));
    if (std::fabs(a.noise(p) - c.noise(p)) > 1e-3f) ++differing;
  }
  EXPECT_GT(differing, 900);
}

TEST(PerlinNoise, FbmAndTurbulenceRespectTheirOctaveBounds) {
  const PerlinNoise noise(2);
  TestRandom random(4);
  const float gain = 0.5f;
  const int octaves = 5;
  const float bound = 1.05f * (1.0f - std::pow(gain, octaves)) / (1.0f - gain);
  for (int i = 0; i < 5000; ++i) {
    const Imath::V3f p = randomPoint(random, 10.0f);
    const float f = noise.fbm(p, octaves, 2.0f, gain);
    const float t = noise.turbulence(p, octaves, 2.0f, gain);
    ASSERT_LE(std::fabs(f), bound);
    ASSERT_GE(t, 0.0f);
    ASSERT_LE(t, bound);
    // One octave of each is plain noise and its absolute value.
    ASSERT_EQ(noise.fbm(p, 1), noise.noise(p));
    ASSERT_EQ(noise.turbulence(p, 1), std::fabs(noise.noise(p)));
  }
}

}  // namespace
}  // namespace tessera::textures
