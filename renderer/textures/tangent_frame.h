#pragma once
// An orthonormal shading frame (T, B, N): N the shading normal, T along a surface "grain"
// (dP/du of the texture coordinates, a brushing direction, or a procedural field) made
// orthogonal to N, and B = N x T. Frame mapping orients anisotropic lobes and tangent-space
// normal maps with it.
#include <Imath/ImathVec.h>

namespace tessera::textures {

struct TangentFrame {
  Imath::V3f t{1.0f, 0.0f, 0.0f};
  Imath::V3f b{0.0f, 1.0f, 0.0f};
  Imath::V3f n{0.0f, 0.0f, 1.0f};

  // Gram-Schmidt of `grain` against `normal`. A grain that is zero or parallel to the normal
  // falls back to an arbitrary (but deterministic) tangent, never NaN.
  static TangentFrame fromNormalAndGrain(const Imath::V3f& normal, const Imath::V3f& grain);

  Imath::V3f toLocal(const Imath::V3f& w) const { return {w.dot(t), w.dot(b), w.dot(n)}; }
  Imath::V3f toWorld(const Imath::V3f& local) const {
    return t * local.x + b * local.y + n * local.z;
  }
};

}  // namespace tessera::textures
