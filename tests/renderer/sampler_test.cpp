// Cook's jittered sampling with code assignment: one sample per cell, permutations that are
// permutations, and pure functions of their inputs.
#include "renderer/sampler.h"

#include <gtest/gtest.h>

#include <set>

#include "renderer/util/hash.h"

namespace tessera {
namespace {

TEST(Sampler, EveryCellOfThePixelGetsExactlyOneSamplePerSet) {
  for (uint32_t grid : {1u, 2u, 3u, 4u, 5u, 8u}) {
    PixelSampler s(42, 3, 17, 9, grid);
    const uint32_t n = grid * grid;
    for (uint32_t set = 0; set < 3; ++set) {
      std::vector<int> count(n, 0);
      for (uint32_t j = 0; j < n; ++j) {
        s.startSample(set * n + j);
        Vec2 p = s.pixelPosition();
        ASSERT_GE(p.x, 0.0f);
        ASSERT_LT(p.x, 1.0f);
        ASSERT_GE(p.y, 0.0f);
        ASSERT_LT(p.y, 1.0f);
        int cx = static_cast<int>(p.x * grid), cy = static_cast<int>(p.y * grid);
        count[cy * grid + cx]++;
      }
      for (uint32_t c = 0; c < n; ++c) EXPECT_EQ(count[c], 1) << "grid " << grid << " cell " << c;
    }
  }
}

TEST(Sampler, OtherDimensionsAreStratifiedAndDecorrelatedFromThePixelCell) {
  const uint32_t grid = 4, n = 16;
  PixelSampler s(7, 0, 100, 200, grid);
  for (uint32_t d = 1; d < 12; ++d) {
    std::set<uint32_t> cells;
    for (uint32_t j = 0; j < n; ++j) cells.insert(s.cellOf(j, d));
    EXPECT_EQ(cells.size(), n) << "dimension " << d << " is not a permutation";
  }
  // Dimension 2's code assignment differs from the pixel's (identity) in most pixels.
  int identical = 0;
  for (int px = 0; px < 64; ++px) {
    PixelSampler t(7, 0, px, 0, grid);
    bool same = true;
    for (uint32_t j = 0; j < n; ++j) same &= t.cellOf(j, 2) == j;
    identical += same;
  }
  EXPECT_LE(identical, 1);
}

TEST(Sampler, OneDimensionalValuesFillAllStrata) {
  PixelSampler s(1, 0, 5, 5, 4);
  std::vector<int> strata(16, 0);
  for (uint32_t j = 0; j < 16; ++j) {
    s.startSample(j);
    s.next2D();  // a 2-D dimension first, like the lens
    float v = s.next1D();
    ASSERT_GE(v, 0.0f);
    ASSERT_LT(v, 1.0f);
    strata[static_cast<int>(v * 16)]++;
  }
  for (int c : strata) EXPECT_EQ(c, 1);
}

TEST(Sampler, SameInputsGiveTheSameValuesAndDifferentSeedsDiffer) {
  PixelSampler a(99, 2, 3, 4, 4), b(99, 2, 3, 4, 4), c(100, 2, 3, 4, 4);
  int differ = 0;
  for (uint32_t i = 0; i < 64; ++i) {
    a.startSample(i);
    b.startSample(i);
    c.startSample(i);
    EXPECT_EQ(a.pixelPosition(), b.pixelPosition());
    for (int d = 0; d < 6; ++d) {
      Vec2 va = a.next2D(), vb = b.next2D(), vc = c.next2D();
      EXPECT_EQ(va, vb);
      differ += va != vc;
    }
  }
  EXPECT_GT(differ, 300);
}

TEST(Sampler, PermuteIndexIsABijectionForAnySize) {
  for (uint32_t n : {1u, 2u, 3u, 7u, 9u, 16u, 25u, 100u, 1000u}) {
    for (uint64_t key : {0ull, 1ull, 0xdeadbeefull, 123456789123ull}) {
      std::set<uint32_t> seen;
      for (uint32_t i = 0; i < n; ++i) {
        uint32_t p = permuteIndex(i, n, key);
        ASSERT_LT(p, n);
        seen.insert(p);
      }
      EXPECT_EQ(seen.size(), n);
    }
  }
}

TEST(Sampler, JitteredMeanOfALinearFunctionIsNearlyExact) {
  // Stratification: the mean of x over a 4x4 jittered set has error << 1/sqrt(16).
  double worst = 0;
  for (int px = 0; px < 200; ++px) {
    PixelSampler s(3, 0, px, 1, 4);
    double sum = 0;
    for (uint32_t j = 0; j < 16; ++j) {
      s.startSample(j);
      sum += s.pixelPosition().x;
    }
    worst = std::max(worst, std::fabs(sum / 16 - 0.5));
  }
  EXPECT_LT(worst, 0.08);  // independent random samples reach about 0.2 here
}

}  // namespace
}  // namespace tessera
