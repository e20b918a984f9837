#include "renderer/radiosity/solution_key.h"

#include <bit>
#include <cstring>

namespace tessera::radiosity {

namespace {

class Fnv1a {
 public:
  void bytes(const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) {
      hash_ ^= p[i];
      hash_ *= 0x100000001b3ull;
    }
  }
  void u64(uint64_t v) { bytes(&v, sizeof(v)); }
  // -0.0 and 0.0 give the same answer, so they hash the same.
  void f64(double v) { u64(v == 0.0 ? 0 : std::bit_cast<uint64_t>(v)); }
  uint64_t value() const { return hash_; }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace

uint64_t solutionKey(const std::vector<RadiositySurface>& surfaces, const RadiositySettings& s,
                     const std::vector<RadiosityPointLight>& pointLights) {
  Fnv1a h;
  h.u64(2);  // version of this key's layout and of the meshing (2: exposed patch areas)
  h.f64(s.patchSize);
  h.u64(static_cast<uint64_t>(s.method));
  h.u64(static_cast<uint64_t>(s.hemicubeResolution));
  h.u64(static_cast<uint64_t>(s.hemicubeOrigins));
  h.u64(static_cast<uint64_t>(s.raySamples));
  h.u64(static_cast<uint64_t>(s.solver));
  h.f64(s.shootingThreshold);
  h.u64(static_cast<uint64_t>(s.maxShots));
  h.u64(static_cast<uint64_t>(s.shootersPerRound));
  h.f64(s.tolerance);
  h.u64(static_cast<uint64_t>(s.maxIterations));
  h.u64(surfaces.size());
  for (const RadiositySurface& surface : surfaces) {
    h.u64(surface.positions.size());
    for (const auto& p : surface.positions) {
      h.f64(p.x);
      h.f64(p.y);
      h.f64(p.z);
    }
    h.u64(surface.triangles.size());
    for (const auto& t : surface.triangles) h.bytes(t.data(), sizeof(uint32_t) * 3);
    for (int c = 0; c < 3; ++c) h.f64(surface.reflectivity[c]);
    for (int c = 0; c < 3; ++c) h.f64(surface.emission[c]);
    h.u64(surface.twoSided ? 1 : 0);
  }
  // Appended only when grouped, so keys of ungrouped solves are unchanged.
  if (s.shooterGroup != 1) {
    h.u64(0x67726f7570);  // "group"
    h.u64(static_cast<uint64_t>(s.shooterGroup));
  }
  // Appended only when present, so keys of scenes without point lights are unchanged.
  if (!pointLights.empty()) {
    h.u64(pointLights.size());
    for (const RadiosityPointLight& l : pointLights) {
      for (int c = 0; c < 3; ++c) h.f64(l.position[c]);
      for (int c = 0; c < 3; ++c) h.f64(l.intensity[c]);
      for (int c = 0; c < 3; ++c) h.f64(l.direction[c]);
      h.f64(l.cosCone);
      h.f64(l.cosEdge);
    }
  }
  return h.value();
}

std::string keyToHex(uint64_t key) {
  static const char* digits = "0123456789abcdef";
  std::string hex(16, '0');
  for (int i = 15; i >= 0; --i, key >>= 4) hex[i] = digits[key & 15];
  return hex;
}

}  // namespace tessera::radiosity
