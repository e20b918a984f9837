#include "renderer/textures/perlin_noise.h"

#include <cmath>
#include <numeric>

namespace tessera::textures {
namespace {

// splitmix64: a tiny, well-mixed generator that is fully specified (unlike std:: engines'
// distributions), so the permutation is the same everywhere.
uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// 6t^5 - 15t^4 + 10t^3: zero first and second derivatives at 0 and 1, so the noise has no
// visible creases at lattice cell borders (the "improved" part of improved noise).
float fade(float t) {
  return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}

float lerp(float t, float a, float b) {
  return a + t * (b - a);
}

// Dot product of (x, y, z) with one of the 12 cube-edge directions (1,1,0), (1,0,1), (0,1,1)
// and their sign variants, picked by the low 4 bits of the hash (16 cases, 4 repeated).
float gradientDot(int hash, float x, float y, float z) {
  const int h = hash & 15;
  const float a = h < 8 ? x : y;
  const float b = h < 4 ? y : (h == 12 || h == 14 ? x : z);
  return ((h & 1) ? -a : a) + ((h & 2) ? -b : b);
}

}  // namespace

PerlinNoise::PerlinNoise(uint64_t seed) {
  std::array<uint8_t, 256> table;
  std::iota(table.begin(), table.end(), 0);
  uint64_t state = seed;
  for (int i = 255; i > 0; --i) {
    const int j = static_cast<int>(splitmix64(state) % static_cast<uint64_t>(i + 1));
    std::swap(table[i], table[j]);
  }
  for (int i = 0; i < 512; ++i) permutation_[i] = table[i & 255];
}

int PerlinNoise::hash(int x, int y, int z) const {
  return permutation_[permutation_[permutation_[x] + y] + z];
}

float PerlinNoise::noise(const Imath::V3f& p) const {
  const float fx = std::floor(p.x), fy = std::floor(p.y), fz = std::floor(p.z);
  // Lattice cell index modulo 256 (works for negative coordinates too).
  const int xi = static_cast<int>(static_cast<int64_t>(fx) & 255);
  const int yi = static_cast<int>(static_cast<int64_t>(fy) & 255);
  const int zi = static_cast<int>(static_cast<int64_t>(fz) & 255);
  const float x = p.x - fx, y = p.y - fy, z = p.z - fz;
  const float u = fade(x), v = fade(y), w = fade(z);

  auto corner = [&](int dx, int dy, int dz) {
    return gradientDot(hash(xi + dx, yi + dy, zi + dz), x - dx, y - dy, z - dz);
  };
  const float x00 = lerp(u, corner(0, 0, 0), corner(1, 0, 0));
  const float x10 = lerp(u, corner(0, 1, 0), corner(1, 1, 0));
  const float x01 = lerp(u, corner(0, 0, 1), corner(1, 0, 1));
  const float x11 = lerp(u, corner(0, 1, 1), corner(1, 1, 1));
  return lerp(w, lerp(v, x00, x10), lerp(v, x01, x11));
}

float PerlinNoise::fbm(const Imath::V3f& p, int octaves, float lacunarity, float gain) const {
  float sum = 0.0f, amplitude = 1.0f;
  Imath::V3f q = p;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude * noise(q);
    amplitude *= gain;
    q *= lacunarity;
  }
  return sum;
}

float PerlinNoise::turbulence(const Imath::V3f& p, int octaves, float lacunarity,
                              float gain) const {
  float sum = 0.0f, amplitude = 1.0f;
  Imath::V3f q = p;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude * std::fabs(noise(q));
    amplitude *= gain;
    q *= lacunarity;
  }
  return sum;
}

}  // namespace tessera::textures
