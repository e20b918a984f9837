#include "renderer/textures/normal_map.h"

#include <algorithm>

namespace tessera::textures {

Imath::V3f applyNormalMap(const Imath::C3f& texel, const TangentFrame& frame, bool flipGreen) {
  Imath::V3f local(2.0f * texel.x - 1.0f, 2.0f * texel.y - 1.0f, 2.0f * texel.z - 1.0f);
  if (flipGreen) local.y = -local.y;
  local.z = std::max(local.z, 1e-3f);
  return frame.toWorld(local).normalized();
}

}  // namespace tessera::textures
