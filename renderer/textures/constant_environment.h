#pragma once
// A constant background of one radiance in every direction (the furnace test's environment),
// sampled uniformly over the sphere.
#include "renderer/textures/environment.h"

namespace tessera::textures {

class ConstantEnvironment : public Environment {
 public:
  explicit ConstantEnvironment(const Imath::C3f& radiance) : radiance_(radiance) {}
  Imath::C3f radiance(const Imath::V3f& direction) const override;
  EnvironmentSample sample(float u1, float u2) const override;
  float pdf(const Imath::V3f& direction) const override;

 private:
  Imath::C3f radiance_;
};

}  // namespace tessera::textures
