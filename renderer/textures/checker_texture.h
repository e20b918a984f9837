#pragma once
// Checkerboards: 2-D over texture coordinates (s, t) and 3-D (solid) over object space.
// The 2-D one can be box-filtered over a footprint analytically, so a checker plane receding
// to the horizon fades to the mean colour instead of aliasing.
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

namespace tessera::textures {

struct CheckerParameters {
  Imath::C3f even{0.9f, 0.9f, 0.9f};  // colour of the square containing the origin's corner
  Imath::C3f odd{0.1f, 0.1f, 0.1f};
  float squaresPerUnit = 8.0f;  // squares per unit of s/t (2-D) or object space (3-D)
};

class CheckerTexture {
 public:
  explicit CheckerTexture(const CheckerParameters& parameters) : parameters_(parameters) {}

  // Weight of `odd`: 1 where floor(n s) + floor(n t) is odd, else 0.
  float weight2D(float s, float t) const;
  // The same averaged over the box [s - ds/2, s + ds/2] x [t - dt/2, t + dt/2] (exact integral;
  // ds, dt are the footprint's extents in s and t, e.g. |ds/dx| + |ds/dy|).
  float filteredWeight2D(float s, float t, float ds, float dt) const;
  // Solid checker: parity of floor(n x) + floor(n y) + floor(n z).
  float weight3D(const Imath::V3f& objectPoint) const;

  Imath::C3f evaluate2D(float s, float t, float ds = 0.0f, float dt = 0.0f) const;
  Imath::C3f evaluate3D(const Imath::V3f& objectPoint) const;

 private:
  CheckerParameters parameters_;
};

}  // namespace tessera::textures
