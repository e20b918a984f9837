// The fast fixed-point conversions give the bits of their definitions (fixed_point.h), in every
// band of magnitudes: below 2^51 (the rounding trick), [2^51, 2^52) (where the trick rounds
// wrongly, so nearbyint), up to 2^62 (through int64_t) and beyond (the 128-bit cast).
#include "renderer/radiosity/fixed_point.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {
namespace {

TEST(FixedPoint, FastScaleMatchesToFixedInEveryBand) {
  for (int exponent : {-40, -3, 0, 7, 30}) {
    const FixedScale scale(exponent);
    const double quantum = std::ldexp(1.0, exponent - kFixedFractionBits);
    // Values of the form k * quantum / 2 around each power of two: exact halves (ties to even)
    // and their neighbours, both signs.
    for (int bits = 0; bits <= 70; ++bits) {
      for (double offset : {-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.5, 3.0}) {
        for (double sign : {1.0, -1.0}) {
          const double x = sign * (std::ldexp(1.0, bits) + offset) * quantum;
          EXPECT_TRUE(scale(x) == toFixed(x, exponent))
              << "exponent " << exponent << ", 2^" << bits << " + " << offset << ", sign " << sign;
        }
      }
    }
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int mismatches = 0;
    for (int i = 0; i < 200000; ++i) {
      const double x = unit(random) * std::ldexp(1.0, exponent - 12 + (i % 24));
      mismatches += !(scale(x) == toFixed(x, exponent));
    }
    EXPECT_EQ(mismatches, 0) << "exponent " << exponent;
  }
}

TEST(FixedPoint, FastUnscaleMatchesFromFixed) {
  for (int exponent : {-40, 0, 30}) {
    const FixedUnscale unscale(exponent);
    for (int bits = 0; bits < 120; ++bits)
      for (FixedSum delta : {FixedSum{-1}, FixedSum{0}, FixedSum{1}}) {
        const FixedSum v = (FixedSum{1} << bits) + delta;
        EXPECT_EQ(unscale(v), fromFixed(v, exponent)) << bits;
        EXPECT_EQ(unscale(-v), fromFixed(-v, exponent)) << bits;
      }
  }
}

TEST(FixedPoint, OutOfRangeAndNonFiniteContributionsAreRefused) {
  const FixedScale scale(0);
  for (double x : {std::ldexp(1.0, 60), -std::ldexp(1.0, 60), std::nan(""), HUGE_VAL})
    EXPECT_THROW(scale(x), RadiosityError) << x;
}

}  // namespace
}  // namespace tessera::radiosity
