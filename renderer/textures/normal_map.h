#pragma once
// Tangent-space normal maps as users bake them (OpenGL convention, "+Y up"): a texel's RGB in
// [0, 1] encodes the normal (2 R - 1, 2 G - 1, 2 B - 1) in the frame (T, B, N), so the flat
// colour (0.5, 0.5, 1) means "unchanged". DirectX-style maps (green down) set flipGreen.
// The texture must be read as data (no sRGB decoding).
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

#include "renderer/textures/tangent_frame.h"

namespace tessera::textures {

// The perturbed unit normal in world space. A texel decoding to a zero or below-surface vector
// is clamped to the upper hemisphere so shading never sees a NaN or back-facing normal.
Imath::V3f applyNormalMap(const Imath::C3f& texel, const TangentFrame& frame,
                          bool flipGreen = false);

}  // namespace tessera::textures
