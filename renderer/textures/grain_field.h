#pragma once
// Procedural grain directions for frame mapping, where texture coordinates do not give one:
// circles about an axis (turned or spun metal such as a wheel, the tracks of a lathe) and a
// fixed brushing direction. The result is any non-unit vector; TangentFrame projects it onto
// the surface.
#include <Imath/ImathVec.h>

namespace tessera::textures {

// Tangent of the circle about the line (center, axis) through p: axis x (p - center).
// On the axis itself it is zero, and TangentFrame then picks its fallback tangent.
inline Imath::V3f radialGrain(const Imath::V3f& p, const Imath::V3f& center,
                              const Imath::V3f& axis) {
  return axis.cross(p - center);
}

}  // namespace tessera::textures
