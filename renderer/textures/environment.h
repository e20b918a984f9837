#pragma once
// The background that rays leaving the scene see, usable as a light: radiance by direction,
// and importance sampling of directions for next-event estimation in the `distributed` and
// `path` integrators. With reflection mapping (the seed's "poor person's ray tracing") mirror
// and glass directions call `radiance` directly instead of tracing into the scene.
// Directions are world-space unit vectors pointing away from the scene, y up.
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

namespace tessera::textures {

struct EnvironmentSample {
  Imath::V3f direction{0.0f, 1.0f, 0.0f};
  Imath::C3f radiance{0.0f, 0.0f, 0.0f};
  float pdf = 0.0f;  // per unit solid angle
};

class Environment {
 public:
  virtual ~Environment() = default;
  // Radiance arriving from `direction` (W m^-2 sr^-1). Thread-safe.
  virtual Imath::C3f radiance(const Imath::V3f& direction) const = 0;
  // A direction drawn with density pdf (solid angle), (u1, u2) in [0, 1)^2. Thread-safe.
  virtual EnvironmentSample sample(float u1, float u2) const = 0;
  // Density `sample` gives `direction`, for multiple importance sampling. Thread-safe.
  virtual float pdf(const Imath::V3f& direction) const = 0;
};

}  // namespace tessera::textures
