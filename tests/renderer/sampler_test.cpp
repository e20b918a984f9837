// Owen-scrambled Sobol' points: every power-of-two block stratified in all elementary
// intervals, dimensions decorrelated, error that falls faster than independent jittered sets,
// and pure functions of their inputs.
#include "renderer/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "renderer/util/hash.h"

namespace tessera {
namespace {

// True when the samples [first, first + n) of `dimension` put exactly one point in each
// elementary interval of area 1/n: (2^a x 2^b) cells for every a + b = log2 n.
bool isNet(const PixelSampler& s, uint32_t dimension, uint32_t first, uint32_t n) {
  int m = 0;
  while ((1u << m) < n) ++m;
  for (int a = 0; a <= m; ++a) {
    const uint32_t cx = 1u << a, cy = 1u << (m - a);
    std::vector<int> count(n, 0);
    for (uint32_t i = first; i < first + n; ++i) {
      Vec2 p = s.point2D(i, dimension);
      if (!(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1)) return false;
      count[static_cast<uint32_t>(p.y * cy) * cx + static_cast<uint32_t>(p.x * cx)]++;
    }
    for (int c : count)
      if (c != 1) return false;
  }
  return true;
}

TEST(Sampler, EveryPowerOfTwoBlockIsStratifiedInAllElementaryIntervals) {
  for (int px = 0; px < 8; ++px) {
    PixelSampler s(42, 3, px, 9, 4);
    for (uint32_t d = 0; d < 10; ++d) {
      for (uint32_t n : {1u, 2u, 4u, 16u, 64u, 256u})
        EXPECT_TRUE(isNet(s, d, 0, n)) << d << " " << n;
      // Later aligned blocks too: adaptive sampling adds sets of 16 after the first ones.
      for (uint32_t block = 1; block < 4; ++block)
        EXPECT_TRUE(isNet(s, d, 16 * block, 16)) << "dimension " << d << " block " << block;
    }
  }
}

TEST(Sampler, OneDimensionalValuesFillAllStrata) {
  PixelSampler s(1, 0, 5, 5, 4);
  for (uint32_t n : {16u, 64u}) {
    std::vector<int> strata(n, 0);
    for (uint32_t j = 0; j < n; ++j) {
      s.startSample(j);
      s.next2D();  // a 2-D dimension first, like the lens
      float v = s.next1D();
      ASSERT_GE(v, 0.0f);
      ASSERT_LT(v, 1.0f);
      strata[static_cast<int>(v * n)]++;
    }
    for (int c : strata) EXPECT_EQ(c, 1);
  }
}

TEST(Sampler, DimensionsAndPixelsAreDecorrelated) {
  // The pairing of one dimension's strata with another's differs from pixel to pixel and from
  // dimension to dimension (no two share a sample order).
  int identical = 0;
  for (int px = 0; px < 64; ++px) {
    PixelSampler t(7, 0, px, 0, 4);
    bool same = true;
    for (uint32_t j = 0; j < 16; ++j)
      same &= static_cast<int>(t.point1D(j, 2) * 16) == static_cast<int>(t.point2D(j, 0).x * 16);
    identical += same;
  }
  EXPECT_LE(identical, 1);
  // Sample correlation between dimensions is small (|r| ~ 1/sqrt(n) for independent values).
  PixelSampler s(7, 0, 100, 200, 4);
  const int n = 1024;
  double worst = 0;
  for (uint32_t a = 0; a < 6; ++a)
    for (uint32_t b = a + 1; b < 6; ++b) {
      double sab = 0, sa = 0, sb = 0, saa = 0, sbb = 0;
      for (int i = 0; i < n; ++i) {
        double x = s.point2D(i, a).x, y = s.point2D(i, b).y;
        sab += x * y, sa += x, sb += y, saa += x * x, sbb += y * y;
      }
      double cov = sab / n - sa / n * sb / n;
      double r = cov / std::sqrt((saa / n - sa * sa / n / n) * (sbb / n - sb * sb / n / n));
      worst = std::max(worst, std::fabs(r));
    }
  EXPECT_LT(worst, 0.12);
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

// Burley's Owen-scrambled Sobol' pair written out the long way, one bit at a time: the sampler
// computes it with fewer bit reversals, per-pixel seeds and a table; the values must be these.
namespace reference {
uint32_t reverseBits(uint32_t x) {
  uint32_t r = 0;
  for (int b = 0; b < 32; ++b)
    if (x & (1u << b)) r |= 1u << (31 - b);
  return r;
}
uint32_t laineKarras(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}
uint32_t owenScramble(uint32_t x, uint32_t seed) {
  return reverseBits(laineKarras(reverseBits(x), seed));
}
uint32_t sobolSecond(uint32_t i) {
  uint32_t v = 1u << 31, r = 0;
  for (int k = 0; k < 32; ++k, v ^= v >> 1)
    if (i & (1u << k)) r ^= v;
  return r;
}
float toUnit(uint32_t x) {
  return static_cast<float>(x >> 8) / 16777216.0f;
}
uint32_t seedOf(uint64_t seed, int frame, int x, int y, uint32_t dimension) {
  const uint64_t pixel = hashValues(seed, static_cast<uint64_t>(static_cast<int64_t>(frame)),
                                    static_cast<uint64_t>(x), static_cast<uint64_t>(y));
  return static_cast<uint32_t>(mixBits(pixel + 0x9e3779b97f4a7c15ULL * (dimension + 1)));
}
Vec2 point2D(uint32_t index, uint32_t seed) {
  const uint32_t i = owenScramble(index, seed);
  return Vec2(toUnit(owenScramble(reverseBits(i), seed ^ 0x68bc21ebu)),
              toUnit(owenScramble(sobolSecond(i), seed ^ 0x02e5be93u)));
}
float point1D(uint32_t index, uint32_t seed) {
  return point2D(index, seed).x;
}
}  // namespace reference

TEST(Sampler, ValuesAreBurleysOwenScrambledSobolPairs) {
  for (auto [seed, frame, x, y] : {std::tuple<uint64_t, int, int, int>{0, 0, 0, 0},
                                   {7, 3, 100, 37},
                                   {0xfeedfacecafeull, -2, 5, 4095}}) {
    PixelSampler s(seed, frame, x, y, 4);
    // Samples out of order, each drawing a different number of dimensions (past the ones whose
    // seeds the sampler keeps), alternately 1-D and 2-D.
    for (uint32_t index : {0u, 5u, 1u, 200u, 3u, 0xfffffffeu, 17u, 65536u}) {
      s.startSample(index);
      ASSERT_EQ(s.pixelPosition(),
                reference::point2D(index, reference::seedOf(seed, frame, x, y, 0)));
      const uint32_t dimensions = 3 + (index * 37) % 90;
      for (uint32_t d = 1; d <= dimensions; ++d) {
        const uint32_t ds = reference::seedOf(seed, frame, x, y, d);
        if ((d + index) % 2) {
          ASSERT_EQ(s.next1D(), reference::point1D(index, ds)) << index << " " << d;
          ASSERT_EQ(s.point1D(index, d), reference::point1D(index, ds));
        } else {
          ASSERT_EQ(s.next2D(), reference::point2D(index, ds)) << index << " " << d;
          ASSERT_EQ(s.point2D(index, d), reference::point2D(index, ds));
        }
      }
    }
  }
}

// A camera-ray batch traces copies of a pixel's sampler and hands the seeds they hashed back
// (adoptSeeds): a sampler that adopted them draws the same values as one that never did, past
// the kept dimensions too; another pixel's seeds are not taken.
TEST(Sampler, AdoptedSeedsChangeNoValue) {
  PixelSampler fresh(7, 2, 5, 9, 4), adopting(7, 2, 5, 9, 4), copy(7, 2, 5, 9, 4);
  copy.startSample(3);
  for (int d = 0; d < 40; ++d) copy.next2D();
  adopting.adoptSeeds(copy);
  PixelSampler otherPixel(7, 2, 6, 9, 4);
  for (int d = 0; d < 90; ++d) otherPixel.next1D();
  adopting.adoptSeeds(otherPixel);
  for (uint32_t index : {0u, 1u, 17u, 255u, 4096u}) {
    fresh.startSample(index);
    adopting.startSample(index);
    ASSERT_EQ(fresh.pixelPosition().x, adopting.pixelPosition().x);
    for (int d = 0; d < 100; ++d) {
      if (d % 3 == 0) {
        ASSERT_EQ(fresh.next1D(), adopting.next1D()) << index << " " << d;
      } else {
        const Vec2 a = fresh.next2D(), b = adopting.next2D();
        ASSERT_EQ(a.x, b.x) << index << " " << d;
        ASSERT_EQ(a.y, b.y) << index << " " << d;
      }
    }
  }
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

TEST(Sampler, MeanOfALinearFunctionIsNearlyExact) {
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
  EXPECT_LT(worst, 0.04);  // one point per 1/16 strip: at most 1/32; random samples reach ~0.2
}

TEST(Sampler, ErrorOfAnEdgeFallsFasterThanWithIndependentSets) {
  // A pixel cut by an edge (the disk of radius 0.8 about a corner): the RMS error over pixels
  // of the covered-area estimate. Independent jittered sets of 16 fall as 1/sqrt(sets), i.e.
  // x 1/4 from 16 to 256 samples; a (0,2)-sequence falls as N^-3/4, x 1/8.
  auto rms = [](uint32_t n) {
    const double exact = M_PI * 0.64 / 4;
    double sq = 0;
    for (int px = 0; px < 400; ++px) {
      PixelSampler s(11, 0, px, 3, 4);
      double inside = 0;
      for (uint32_t i = 0; i < n; ++i) {
        Vec2 p = s.point2D(i, 3);
        inside += p.x * p.x + p.y * p.y < 0.64;
      }
      sq += (inside / n - exact) * (inside / n - exact);
    }
    return std::sqrt(sq / 400);
  };
  const double e16 = rms(16), e256 = rms(256);
  std::printf("edge RMS error: 16 samples %.4g, 256 samples %.4g (ratio %.3g)\n", e16, e256,
              e256 / e16);
  EXPECT_LT(e256, e16 / 6);
}

}  // namespace
}  // namespace tessera
