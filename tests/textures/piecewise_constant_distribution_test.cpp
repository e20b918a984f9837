// Piecewise-constant distributions: densities integrate to 1, sampling inverts the CDF, and
// cells are drawn in proportion to their weights.
#include "renderer/textures/piecewise_constant_distribution.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/textures/test_random.h"

namespace tessera::textures {
namespace {

using testing::TestRandom;

TEST(PiecewiseConstant1D, DrawsCellsInProportionToWeights) {
  const PiecewiseConstant1D d({1.0f, 0.0f, 3.0f, 4.0f});
  EXPECT_DOUBLE_EQ(d.integral(), 2.0);
  EXPECT_FLOAT_EQ(d.pdf(0.1f), 0.5f);
  EXPECT_FLOAT_EQ(d.pdf(0.3f), 0.0f);
  EXPECT_FLOAT_EQ(d.pdf(0.9f), 2.0f);
  TestRandom random(1);
  int counts[4] = {0, 0, 0, 0};
  const int n = 80000;
  for (int i = 0; i < n; ++i) {
    float density = 0;
    size_t cell = 0;
    const float x = d.sample(random.uniform(), &density, &cell);
    ASSERT_EQ(cell, static_cast<size_t>(x * 4));
    ASSERT_FLOAT_EQ(density, d.pdf(x));
    ++counts[cell];
  }
  EXPECT_EQ(counts[1], 0);
  EXPECT_NEAR(counts[0] / double(n), 1.0 / 8, 0.005);
  EXPECT_NEAR(counts[2] / double(n), 3.0 / 8, 0.008);
  EXPECT_NEAR(counts[3] / double(n), 4.0 / 8, 0.008);
}

TEST(PiecewiseConstant1D, AllZeroWeightsSampleUniformly) {
  const PiecewiseConstant1D d({0.0f, 0.0f});
  EXPECT_FLOAT_EQ(d.pdf(0.2f), 1.0f);
  float density = 0;
  EXPECT_NEAR(d.sample(0.75f, &density, nullptr), 0.75f, 1e-6f);
  EXPECT_FLOAT_EQ(density, 1.0f);
}

TEST(PiecewiseConstant2D, DensityIntegratesToOneAndMatchesSamples) {
  const size_t w = 5, h = 3;
  std::vector<float> weights(w * h);
  for (size_t i = 0; i < weights.size(); ++i) weights[i] = static_cast<float>((i * 7) % 5);
  const PiecewiseConstant2D d(weights, w, h);
  double integral = 0.0;
  for (size_t y = 0; y < h; ++y)
    for (size_t x = 0; x < w; ++x)
      integral += d.pdf({(x + 0.5f) / w, (y + 0.5f) / h}) / double(w * h);
  EXPECT_NEAR(integral, 1.0, 1e-6);
  TestRandom random(2);
  for (int i = 0; i < 2000; ++i) {
    float density = 0;
    const Imath::V2f p = d.sample({random.uniform(), random.uniform()}, &density);
    ASSERT_GT(density, 0.0f);
    ASSERT_NEAR(density, d.pdf(p), 1e-5f * density);
    ASSERT_GT(weights[static_cast<size_t>(p.y * h) * w + static_cast<size_t>(p.x * w)], 0.0f);
  }
}

}  // namespace
}  // namespace tessera::textures
