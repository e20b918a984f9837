#pragma once
// How a point of a surface gets texture coordinates: a parameterization P -> (u, v) with its
// tangents dP/du, dP/dv (from OBJ texture coordinates, or planar, cylindrical, spherical
// projections), followed by the linear (u, v) -> (s, t) map. Pixel footprints dP/dx, dP/dy
// map to (s, t) footprints through the tangents, and bump mapping uses the same tangents.
#include <Imath/ImathVec.h>

#include "renderer/textures/linear_texture_map.h"
#include "renderer/textures/texture_footprint.h"

namespace tessera::textures {

// Surface parameters at a point with the surface's partial derivatives there.
struct SurfaceParameterization {
  Imath::V2f uv{0.0f, 0.0f};
  Imath::V3f dPdu{0.0f, 0.0f, 0.0f};
  Imath::V3f dPdv{0.0f, 0.0f, 0.0f};
};

// A projection mapping evaluated in object space; `surfacePoint` is its inverse on the
// reference surface (plane, cylinder, sphere), used by tests and by scene generators.
class TextureMapping {
 public:
  virtual ~TextureMapping() = default;
  virtual SurfaceParameterization parameterize(const Imath::V3f& objectPoint) const = 0;
  virtual Imath::V3f surfacePoint(const Imath::V2f& uv) const = 0;
};

// What a shader needs to look a texture up and to bump-map: (s, t), the tangents along s and t,
// and the footprint in (s, t).
struct TextureCoordinates {
  Imath::V2f st{0.0f, 0.0f};
  Imath::V3f dPds{0.0f, 0.0f, 0.0f};
  Imath::V3f dPdt{0.0f, 0.0f, 0.0f};
  TextureFootprint footprint;
};

// Projects the pixel footprint (dPdx, dPdy: position change per image step, from ray
// differentials) onto the tangent plane spanned by dPdu, dPdv (least squares, so it also works
// for non-orthogonal tangents) and converts to (s, t). Degenerate tangents give a zero
// footprint rather than NaNs.
TextureCoordinates toTextureCoordinates(const SurfaceParameterization& surface,
                                        const LinearTextureMap& linearMap, const Imath::V3f& dPdx,
                                        const Imath::V3f& dPdy);

}  // namespace tessera::textures
