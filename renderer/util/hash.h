#pragma once
// Hashing for deterministic random numbers: every random value in Tessera is a pure function of
// (seed, frame, pixel, sample index, dimension), so images do not depend on scheduling.
#include <cstdint>

namespace tessera {

// A strong 64-bit finaliser (splitmix64's): every input bit affects every output bit.
constexpr uint64_t mixBits(uint64_t v) {
  v ^= v >> 30;
  v *= 0xbf58476d1ce4e5b9ULL;
  v ^= v >> 27;
  v *= 0x94d049bb133111ebULL;
  v ^= v >> 31;
  return v;
}

// Hash of any number of integers.
template <typename... Ts>
constexpr uint64_t hashValues(uint64_t first, Ts... rest) {
  uint64_t h = mixBits(first + 0x9e3779b97f4a7c15ULL);
  ((h = mixBits(h ^ (static_cast<uint64_t>(rest) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2)))),
   ...);
  return h;
}

// A uniform float in [0, 1) from 24 high bits of a hash (exactly representable, never 1).
constexpr float hashToUnitFloat(uint64_t h) {
  return static_cast<float>(h >> 40) * (1.0f / 16777216.0f);
}

// A bijection of [0, n) keyed by `key`: cycle-walking over the enclosing power of two with an
// invertible mix (xor, odd multiply, xorshift are all bijections on w bits).
constexpr uint32_t permuteIndex(uint32_t index, uint32_t n, uint64_t key) {
  if (n <= 1) return 0;
  uint32_t mask = n - 1;
  mask |= mask >> 1;
  mask |= mask >> 2;
  mask |= mask >> 4;
  mask |= mask >> 8;
  mask |= mask >> 16;
  const uint32_t k0 = static_cast<uint32_t>(key);
  const uint32_t k1 = static_cast<uint32_t>(key >> 32) | 1u;
  const uint32_t k2 = static_cast<uint32_t>(mixBits(key)) | 1u;
  uint32_t x = index;
  do {
    x ^= k0;
    x &= mask;
    x = (x * k1) & mask;
    x ^= (x & mask) >> 3;
    x = (x * k2) & mask;
    x ^= (x & mask) >> 5;
    x = (x + (k0 >> 7)) & mask;
    x ^= (x & mask) >> 2;
  } while (x >= n);
  return x;
}

}  // namespace tessera
