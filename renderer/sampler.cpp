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

constexpr uint32_t owenScramble(uint32_t x, uint32_t seed) {
  return reverseBits(laineKarras(reverseBits(x), seed));
}

// Sobol's second dimension (the first is the bit reversal of the index): direction numbers
// v_0 = 2^31, v_k = v_(k-1) ^ (v_(k-1) >> 1). Tabulated a byte of the index at a time.
using SobolTable = std::array<std::array<uint32_t, 256>, 4>;
constexpr SobolTable makeSobolTable() {
  SobolTable t{};
  uint32_t v[32] = {};
  v[0] = 1u << 31;
  for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
  for (int byte = 0; byte < 4; ++byte)
    for (uint32_t b = 0; b < 256; ++b) {
      uint32_t r = 0;
      for (int j = 0; j < 8; ++j)
        if (b & (1u << j)) r ^= v[8 * byte + j];
      t[byte][b] = r;
    }
  return t;
}
constexpr SobolTable kSobolTable = makeSobolTable();

inline uint32_t sobolSecond(uint32_t i) {
  return kSobolTable[0][i & 0xff] ^ kSobolTable[1][(i >> 8) & 0xff] ^
         kSobolTable[2][(i >> 16) & 0xff] ^ kSobolTable[3][i >> 24];
}

// 24 high bits: exactly representable, never 1.
inline float toUnit(uint32_t x) {
  return static_cast<float>(x >> 8) * (1.0f / 16777216.0f);
}

inline uint32_t dimensionSeed(uint64_t pixelKey, uint32_t dimension) {
  return static_cast<uint32_t>(mixBits(pixelKey + 0x9e3779b97f4a7c15ULL * (dimension + 1)));
}

}  // namespace

PixelSampler::PixelSampler(uint64_t seed, int frame, int pixelX, int pixelY, uint32_t grid)
    : pixelKey_(hashValues(seed, static_cast<uint64_t>(static_cast<int64_t>(frame)),
                           static_cast<uint64_t>(pixelX), static_cast<uint64_t>(pixelY))),
      pixelSeed_(dimensionSeed(pixelKey_, 0)),
      cells_(grid < 1 ? 1 : grid * grid) {}

void PixelSampler::startSample(uint32_t index) {
  index_ = index;
  dimension_ = 1;
}

// Sobol's first dimension is reverseBits(i), so its Owen scramble,
// owenScramble(reverseBits(i), s) = reverseBits(laineKarras(reverseBits(reverseBits(i)), s)),
// is reverseBits(laineKarras(i, s)): two bit reversals fewer per sample, the same bits.
namespace {
Vec2 scrambledPoint2D(uint32_t sampleIndex, uint32_t seed) {
  const uint32_t i = owenScramble(sampleIndex, seed);
  const uint32_t x = reverseBits(laineKarras(i, seed ^ 0x68bc21ebu));
  const uint32_t y = owenScramble(sobolSecond(i), seed ^ 0x02e5be93u);
  return Vec2(toUnit(x), toUnit(y));
}
}  // namespace

Vec2 PixelSampler::point2D(uint32_t sampleIndex, uint32_t dimension) const {
  return scrambledPoint2D(sampleIndex,
                          dimension == 0 ? pixelSeed_ : dimensionSeed(pixelKey_, dimension));
}

float PixelSampler::point1D(uint32_t sampleIndex, uint32_t dimension) const {
  const uint32_t seed = dimensionSeed(pixelKey_, dimension);
  const uint32_t i = owenScramble(sampleIndex, seed);
  return toUnit(reverseBits(laineKarras(i, seed ^ 0x68bc21ebu)));
}

Vec2 PixelSampler::pixelPosition() const {
  return scrambledPoint2D(index_, pixelSeed_);
}

float PixelSampler::next1D() {
  return point1D(index_, dimension_++);
}

Vec2 PixelSampler::next2D() {
  return point2D(index_, dimension_++);
}

}  // namespace tessera
