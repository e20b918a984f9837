#include "renderer/sampler.h"

#include <array>

#include "renderer/util/hash.h"

namespace tessera {
namespace {

// A byte swap (one instruction) reverses the bytes; three swap steps reverse the bits in each.
constexpr uint32_t reverseBits(uint32_t x) {
  x = __builtin_bswap32(x);
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  return ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
}
static_assert(reverseBits(1u) == 0x80000000u && reverseBits(0x12345678u) == 0x1e6a2c48u);

// Laine and Karras' hash: a bijection in which each output bit depends only on that bit and
// the bits below it, so that, applied to the reversed bits, it is a nested uniform (Owen)
// scramble: every aligned block of 2^k values maps onto an aligned block of 2^k values.
constexpr uint32_t laineKarras(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

// (The Owen scramble of x is owenScramble(x, seed) = reverseBits(laineKarras(reverseBits(x),
// seed)); the points below are written with as few reversals as give the same bits.)

// Two bit reversals for the price of one: the 32-bit halves of a 64-bit word reversed each in
// place (a 64-bit byte swap swaps the halves too, which the 32-bit shift undoes).
constexpr uint64_t reverseBitsOfHalves(uint64_t x) {
  x = __builtin_bswap64(x);
  x = ((x >> 1) & 0x5555555555555555ull) | ((x & 0x5555555555555555ull) << 1);
  x = ((x >> 2) & 0x3333333333333333ull) | ((x & 0x3333333333333333ull) << 2);
  x = ((x >> 4) & 0x0f0f0f0f0f0f0f0full) | ((x & 0x0f0f0f0f0f0f0f0full) << 4);
  return (x >> 32) | (x << 32);
}
static_assert(reverseBitsOfHalves(0x0000000100000003ull) == 0x80000000c0000000ull);

// Sobol's second dimension (the first is the bit reversal of the index) has direction numbers
// v_0 = 2^31, v_k = v_(k-1) ^ (v_(k-1) >> 1). Its Owen scramble of the shuffled index
// i = reverseBits(r) is reverseBits(laineKarras(reverseBits(sobolSecond(reverseBits(r))), s));
// the inner reverseBits(sobolSecond(reverseBits(r))) is the xor of reverseBits(v_(31-j)) over the
// set bits j of r, tabulated here a byte of r at a time: no bit reversal at all.
using SobolTable = std::array<std::array<uint32_t, 256>, 4>;
constexpr SobolTable makeReversedSobolTable() {
  SobolTable t{};
  uint32_t v[32] = {};
  v[0] = 1u << 31;
  for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
  for (int byte = 0; byte < 4; ++byte)
    for (uint32_t b = 0; b < 256; ++b) {
      uint32_t r = 0;
      for (int j = 0; j < 8; ++j)
        if (b & (1u << j)) r ^= reverseBits(v[31 - (8 * byte + j)]);
      t[byte][b] = r;
    }
  return t;
}
constexpr SobolTable kReversedSobolTable = makeReversedSobolTable();

// reverseBits(sobolSecond(reverseBits(r))).
inline uint32_t reversedSobolSecond(uint32_t r) {
  return kReversedSobolTable[0][r & 0xff] ^ kReversedSobolTable[1][(r >> 8) & 0xff] ^
         kReversedSobolTable[2][(r >> 16) & 0xff] ^ kReversedSobolTable[3][r >> 24];
}

// 24 high bits: exactly representable, never 1.
inline float toUnit(uint32_t x) {
  return static_cast<float>(x >> 8) * (1.0f / 16777216.0f);
}

inline uint32_t dimensionSeed(uint64_t pixelKey, uint32_t dimension) {
  return static_cast<uint32_t>(mixBits(pixelKey + 0x9e3779b97f4a7c15ULL * (dimension + 1)));
}

// Dimension `seed`'s point for the sample whose index, bit-reversed, is `reversedIndex`:
// the index shuffled by the dimension's Owen scramble, i = owenScramble(index, seed), is
// reverseBits(r) with r = laineKarras(reverseBits(index), seed); Sobol's first dimension,
// reverseBits(i), scrambled: owenScramble(reverseBits(i), s1) = reverseBits(laineKarras(i, s1));
// its second: see reversedSobolSecond. Three bit reversals per pair (two of them at once)
// instead of five, the same bits.
inline Vec2 scrambledPoint2D(uint32_t reversedIndex, uint32_t seed) {
  const uint32_t r = laineKarras(reversedIndex, seed);
  const uint32_t x = laineKarras(reverseBits(r), seed ^ 0x68bc21ebu);
  const uint32_t y = laineKarras(reversedSobolSecond(r), seed ^ 0x02e5be93u);
  const uint64_t xy = reverseBitsOfHalves((static_cast<uint64_t>(y) << 32) | x);
  return Vec2(toUnit(static_cast<uint32_t>(xy)), toUnit(static_cast<uint32_t>(xy >> 32)));
}

inline float scrambledPoint1D(uint32_t reversedIndex, uint32_t seed) {
  const uint32_t r = laineKarras(reversedIndex, seed);
  return toUnit(reverseBits(laineKarras(reverseBits(r), seed ^ 0x68bc21ebu)));
}

}  // namespace

PixelSampler::PixelSampler(uint64_t seed, int frame, int pixelX, int pixelY, uint32_t grid)
    : pixelKey_(hashValues(seed, static_cast<uint64_t>(static_cast<int64_t>(frame)),
                           static_cast<uint64_t>(pixelX), static_cast<uint64_t>(pixelY))),
      cells_(grid < 1 ? 1 : grid * grid) {
  seeds_[0] = dimensionSeed(pixelKey_, 0);
}

void PixelSampler::startSample(uint32_t index) {
  reversedIndex_ = reverseBits(index);
  dimension_ = 1;
}

uint32_t PixelSampler::seedOf(uint32_t dimension) {
  if (dimension < seedsKnown_) return seeds_[dimension];
  const uint32_t seed = dimensionSeed(pixelKey_, dimension);
  // Dimensions are drawn in order from 1 in every sample: the next unknown one is this one.
  if (dimension == seedsKnown_ && dimension < kSeedsKept) seeds_[seedsKnown_++] = seed;
  return seed;
}

void PixelSampler::adoptSeeds(const PixelSampler& other) {
  if (other.pixelKey_ != pixelKey_ || other.seedsKnown_ <= seedsKnown_) return;
  for (uint32_t d = seedsKnown_; d < other.seedsKnown_; ++d) seeds_[d] = other.seeds_[d];
  seedsKnown_ = other.seedsKnown_;
}

Vec2 PixelSampler::point2D(uint32_t sampleIndex, uint32_t dimension) const {
  return scrambledPoint2D(reverseBits(sampleIndex), dimensionSeed(pixelKey_, dimension));
}

float PixelSampler::point1D(uint32_t sampleIndex, uint32_t dimension) const {
  return scrambledPoint1D(reverseBits(sampleIndex), dimensionSeed(pixelKey_, dimension));
}

Vec2 PixelSampler::pixelPosition() const {
  return scrambledPoint2D(reversedIndex_, seeds_[0]);
}

float PixelSampler::next1D() {
  return scrambledPoint1D(reversedIndex_, seedOf(dimension_++));
}

Vec2 PixelSampler::next2D() {
  return scrambledPoint2D(reversedIndex_, seedOf(dimension_++));
}

}  // namespace tessera
