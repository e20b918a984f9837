#pragma once
// The seed's linear parametric functions between texture space (s, t) and surface
// parameters (u, v): u = uScale * s + uOffset, v = vScale * t + vOffset. For Hearn & Baker's
// cylinder example (a pattern over a quarter cylinder) uScale = pi / 2, vScale = 1.
#include <Imath/ImathVec.h>

namespace tessera::textures {

struct LinearTextureMap {
  float uScale = 1.0f, uOffset = 0.0f;  // must not be 0
  float vScale = 1.0f, vOffset = 0.0f;  // must not be 0

  Imath::V2f toSurface(const Imath::V2f& st) const {
    return {uScale * st.x + uOffset, vScale * st.y + vOffset};
  }
  Imath::V2f toTexture(const Imath::V2f& uv) const {
    return {(uv.x - uOffset) / uScale, (uv.y - vOffset) / vScale};
  }
};

}  // namespace tessera::textures
