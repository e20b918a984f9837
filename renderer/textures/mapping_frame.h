#pragma once
// The object-space frame a projection mapping is placed in: an origin and three orthonormal
// axes built from an axis and a reference direction (Gram-Schmidt), so scene files may give
// any non-parallel pair.
#include <Imath/ImathVec.h>

namespace tessera::textures {

struct MappingFrame {
  Imath::V3f origin{0.0f, 0.0f, 0.0f};
  Imath::V3f x{1.0f, 0.0f, 0.0f};  // reference direction: u = 0 (angle) or u axis (plane)
  Imath::V3f y{0.0f, 1.0f, 0.0f};  // z cross x
  Imath::V3f z{0.0f, 0.0f, 1.0f};  // axis of a cylinder or sphere, normal of a plane

  // Throws TextureError when axis is zero or parallel to reference.
  static MappingFrame fromAxis(const Imath::V3f& origin, const Imath::V3f& axis,
                               const Imath::V3f& reference);

  Imath::V3f toLocal(const Imath::V3f& p) const {
    const Imath::V3f d = p - origin;
    return {d.dot(x), d.dot(y), d.dot(z)};
  }
  Imath::V3f toObject(const Imath::V3f& local) const {
    return origin + x * local.x + y * local.y + z * local.z;
  }
  Imath::V3f directionToObject(const Imath::V3f& local) const {
    return x * local.x + y * local.y + z * local.z;
  }
};

}  // namespace tessera::textures
