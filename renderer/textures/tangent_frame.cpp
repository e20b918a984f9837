#include "renderer/textures/tangent_frame.h"

#include <cmath>

namespace tessera::textures {

TangentFrame TangentFrame::fromNormalAndGrain(const Imath::V3f& normal, const Imath::V3f& grain) {
  TangentFrame frame;
  frame.n = normal.normalized();
  Imath::V3f tangent = grain - frame.n * grain.dot(frame.n);
  if (tangent.length() < 1e-6f * std::max(1.0f, grain.length())) {
    const Imath::V3f helper =
        std::fabs(frame.n.x) > 0.9f ? Imath::V3f(0.0f, 1.0f, 0.0f) : Imath::V3f(1.0f, 0.0f, 0.0f);
    tangent = helper - frame.n * helper.dot(frame.n);
  }
  frame.t = tangent.normalized();
  frame.b = frame.n.cross(frame.t);
  return frame;
}

}  // namespace tessera::textures
