#pragma once
// Ken Perlin's improved gradient noise (SIGGRAPH 2002) in three dimensions, with fBm and
// turbulence built on it. The permutation table is shuffled from a seed with our own
// Fisher-Yates (std::shuffle is implementation-defined), so the same seed gives the same
// values on every platform, thread and run.
#include <Imath/ImathVec.h>

#include <array>
#include <cstdint>

namespace tessera::textures {

class PerlinNoise {
 public:
  explicit PerlinNoise(uint64_t seed = 0);

  // Gradient noise, zero at every integer lattice point, continuous with continuous first and
  // second derivatives (quintic fade). Values lie in about [-1, 1]: 2e7 random points reach
  // |n| = 1.0004 at most; tests/textures/perlin_noise_test.cpp allows 1.05.
  float noise(const Imath::V3f& p) const;

  // Fractal Brownian motion: sum over octaves of gain^i * noise(lacunarity^i * p).
  // |fbm| <= sum of gain^i * max|noise|.
  float fbm(const Imath::V3f& p, int octaves, float lacunarity = 2.0f, float gain = 0.5f) const;

  // Perlin's turbulence: sum over octaves of gain^i * |noise(lacunarity^i * p)|, >= 0.
  float turbulence(const Imath::V3f& p, int octaves, float lacunarity = 2.0f,
                   float gain = 0.5f) const;

 private:
  int hash(int x, int y, int z) const;
  std::array<uint8_t, 512> permutation_;  // 256 entries, repeated to avoid wrapping indices
};

}  // namespace tessera::textures
