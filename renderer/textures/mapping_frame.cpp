#include "renderer/textures/mapping_frame.h"

#include <fmt/format.h>

#include "renderer/textures/texture_error.h"

namespace tessera::textures {

MappingFrame MappingFrame::fromAxis(const Imath::V3f& origin, const Imath::V3f& axis,
                                    const Imath::V3f& reference) {
  if (axis.length() == 0.0f) throw TextureError("texture mapping: axis must not be zero");
  MappingFrame frame;
  frame.origin = origin;
  frame.z = axis.normalized();
  const Imath::V3f orthogonal = reference - frame.z * reference.dot(frame.z);
  if (orthogonal.length() < 1e-6f * std::max(1.0f, reference.length()))
    throw TextureError(fmt::format(
        "texture mapping: reference direction ({}, {}, {}) must not be zero or parallel to "
        "the axis ({}, {}, {})",
        reference.x, reference.y, reference.z, axis.x, axis.y, axis.z));
  frame.x = orthogonal.normalized();
  frame.y = frame.z.cross(frame.x);
  return frame;
}

}  // namespace tessera::textures
