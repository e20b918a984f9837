#pragma once
// Scene-file vectors and colours (double precision in the proto) as the renderer's floats.
#include "renderer/util/math.h"
#include "tessera/v1/scene.pb.h"

namespace tessera {

inline Vec3 toVec3(const v1::Vec3& v) {
  return Vec3(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}

inline Color toColor(const v1::Rgb& c) {
  return Color(static_cast<float>(c.r()), static_cast<float>(c.g()), static_cast<float>(c.b()));
}

}  // namespace tessera
