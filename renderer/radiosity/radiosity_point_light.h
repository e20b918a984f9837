#pragma once
// A point (or spot) light as the radiosity solver sees it. It is not a patch: it only delivers a
// first, direct irradiance to the patches it sees, which they then reflect like any other light.
// That reflected part is what the hybrid integrator needs from radiosity for scenes lit by point
// lights; the direct part is kept in B_direct, so it is not counted twice.
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

namespace tessera::radiosity {

struct RadiosityPointLight {
  Imath::V3f position{0.0f, 0.0f, 0.0f};
  // Radiant intensity, W/sr per channel.
  Imath::C3f intensity{0.0f, 0.0f, 0.0f};
  // A spot: unit direction; full intensity within cosCone of it, none outside cosEdge, a
  // smoothstep in between (the renderer must use the same falloff). cosEdge <= cosCone.
  // cosEdge = -1 (the default) is an omnidirectional point light.
  Imath::V3f direction{0.0f, 0.0f, -1.0f};
  float cosCone = -1.0f;
  float cosEdge = -1.0f;

  // The intensity towards unit direction `towards`.
  Imath::C3f intensityTowards(const Imath::V3f& towards) const {
    if (cosEdge <= -1.0f) return intensity;
    const float c = towards.dot(direction);
    if (c <= cosEdge) return Imath::C3f(0.0f);
    if (c >= cosCone || cosCone <= cosEdge) return intensity;
    const float t = (c - cosEdge) / (cosCone - cosEdge);
    return intensity * (t * t * (3.0f - 2.0f * t));
  }
};

}  // namespace tessera::radiosity
