#pragma once
// Material lookups at a hit: texture coordinates and tangents from the material's mapping (or
// the mesh's (u, v)), a footprint from the ray differentials, then the textured albedo,
// specular colour and exponent, the bumped or normal-mapped shading normal and the grain of an
// anisotropic lobe. Only called for materials with surface detail.
#include <optional>

#include "renderer/materials.h"
#include "renderer/prepared_frame.h"
#include "renderer/textures/ray_differentials.h"
#include "renderer/textures/texture_mapping.h"

namespace tessera {

// `footprint`: dP/dx, dP/dy of the pixel sample at the hit (none: point lookups).
SurfaceShading shadeSurface(const PreparedFrame& frame, const SurfaceHit& hit,
                            const std::optional<textures::SurfaceDifferential>& footprint);

// The hit's surface parameterization in world space, before the linear (s, t) map: OBJ vt with
// v flipped to image t-down, a sphere's (azimuth, polar angle), or the material's projection.
textures::SurfaceParameterization surfaceParameters(const PreparedFrame& frame,
                                                    const SurfaceHit& hit,
                                                    const SurfaceDetail& detail);

}  // namespace tessera
