#pragma once
// The fixed-point numbers a shooting round sums its contributions in (round_partial.h): a
// contribution x of a round whose largest shot is about 2^exponent is the integer
// nearbyint(x * 2^(64 - exponent)), so sums are exact in any order and over any split of the
// round. toFixed and fromFixed are the definitions; FixedScale and FixedUnscale give the same
// bits faster, for the inner loops.
#include <cmath>
#include <cstdint>

namespace tessera::radiosity {

__extension__ typedef __int128 FixedSum;

inline constexpr int kFixedFractionBits = 64;
// |contribution| / quantum stays below this (a receiver would have to get 2^52 times the shot).
inline constexpr double kFixedLimit = 0x1p116;

// Throws RadiosityError naming the contribution and the round's scale.
[[noreturn]] void fixedOutOfRange(double x, int exponent);

FixedSum toFixed(double x, int exponent);
double fromFixed(FixedSum v, int exponent);

// The factor 2^shift, and whether multiplying by it is exact, as ldexp is: while the factor
// and its inverse are normal doubles (and the product is, which the callers check).
struct PowerOfTwo {
  explicit PowerOfTwo(int shift) : factor(std::ldexp(1.0, shift)) {
    exact = std::isnormal(factor) && std::isnormal(1.0 / factor);
  }
  double factor;
  bool exact = false;
};

// toFixed with the same bits: scaling by an exact power of two; below 2^51 adding and
// subtracting 1.5 * 2^52 rounds to the nearest integer, ties to even, as nearbyint does in the
// default rounding mode (from 2^51 on the sum can leave [2^52, 2^53), where doubles are 1
// apart, so that band calls nearbyint); below 2^62 the integer goes through int64_t (one
// instruction) instead of the 128-bit conversion routine. A shot costs 3 or 6 of these per
// patch its row sees (docs/PERFORMANCE.md, "A cheap hybrid").
class FixedScale {
 public:
  explicit FixedScale(int exponent) : exponent_(exponent), scale_(kFixedFractionBits - exponent) {}
  FixedSum operator()(double x) const {
    if (!scale_.exact) return toFixed(x, exponent_);
    double scaled = x * scale_.factor;
    const double magnitude = std::fabs(scaled);
    if (magnitude < 0x1p51) {
      constexpr double kRound = 0x1.8p52;
      scaled = (scaled + kRound) - kRound;
    } else if (magnitude < 0x1p52) {
      scaled = std::nearbyint(scaled);
    } else if (!(magnitude < kFixedLimit)) {
      fixedOutOfRange(x, exponent_);
    }
    if (magnitude < 0x1p62) return static_cast<int64_t>(scaled);
    return static_cast<FixedSum>(scaled);
  }

 private:
  int exponent_;
  PowerOfTwo scale_;
};

// fromFixed with the same bits: an integer that fits int64_t converts to the same nearest
// double through it, and the power of two is exact.
class FixedUnscale {
 public:
  explicit FixedUnscale(int exponent)
      : exponent_(exponent), scale_(exponent - kFixedFractionBits) {}
  double operator()(FixedSum v) const {
    constexpr FixedSum kInt64 = FixedSum{1} << 62;
    if (!scale_.exact || v >= kInt64 || v <= -kInt64) return fromFixed(v, exponent_);
    const double x = static_cast<double>(static_cast<int64_t>(v)) * scale_.factor;
    // A product below the normal range would round once more than ldexp does.
    return std::isnormal(x) || x == 0.0 ? x : fromFixed(v, exponent_);
  }

 private:
  int exponent_;
  PowerOfTwo scale_;
};

}  // namespace tessera::radiosity
