#pragma once
// How much of each patch the rest of the scene can see. A floor patch half under a box that
// stands on it receives light only on its free half; with its whole area in B = power / area,
// its radiosity came out half as bright, and Gouraud shading spread that darkness beside the box
// (a shadow leak at every contact; -23% next to a block on a room's floor). The same holds for
// a wall behind a light panel hung close to it. Each patch's area becomes its exposed area and
// its centre (the hemicube's origin, where point lights are sampled) the centroid of its exposed
// part, so that the power a patch takes and gives belongs to the part that takes part in the
// exchange.
#include <Imath/ImathVec.h>

#include "renderer/radiosity/patch_mesh.h"

namespace tessera::radiosity {

class PatchScene;

// Sample points per patch side: side^2 points, the centroids of the patch's similar
// sub-triangles. 16 points resolve a patch's exposure to 1/16 of its area for 16 rays a free
// patch (one ray each), about 2 ms for the Cornell box's thousand patches.
inline constexpr int kExposureSamplesPerSide = 4;

// Whether the point p of a patch with unit normal n and unit tangent t lies inside a closed
// object or in a gap that one seals: a ray along n and eight nearly grazing ones (85 degrees from
// n) all first meet the back of a one-sided surface. Under a box standing on the floor, or behind
// a panel 1 mm in front of a wall, a point is enclosed; under a table top it is free (the grazing
// rays leave sideways). A gap counts as sealed where it is lower than about 1/11 of the way out
// (tan 5 degrees), which a light panel's or a rug's gap is and a table's is not.
bool enclosedPoint(const PatchScene& scene, const Imath::V3f& p, const Imath::V3f& n,
                   const Imath::V3f& t, float tNear);

// enclosedPoint for a point p on `patch`, with the patch's own tangent and near distance (a
// step relative to its size, and at least a few float steps of its coordinates).
bool enclosedOnPatch(const PatchScene& scene, const Patch& patch, const Imath::V3f& p);

// Scales every patch's area by its share of free sample points (at least half a point's share,
// so that an area stays positive) and moves its centre to the free point nearest the mean of
// its free points (the mean may lie inside the object). Patches
// with every point free keep their area and centre bit for bit. Deterministic: each patch is
// decided by its own rays, in any thread order.
void applyPatchExposure(PatchMesh& mesh, int samplesPerSide = kExposureSamplesPerSide);

}  // namespace tessera::radiosity
