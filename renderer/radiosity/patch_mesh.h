#pragma once
// The surfaces of a scene cut into patches: every input triangle is split into an n x n grid of
// similar sub-triangles (n the smallest power of two that makes every edge at most the target
// patch size), so a patch is a small triangle with one
// reflectivity, emission, area and normal. Vertices are shared between the patches of one side
// of one surface whose normals differ by less than 30 degrees, so per-vertex radiosity can be the
// area-weighted average of the adjacent patches (Gouraud display) while creases (a box's edges)
// stay sharp. Different surfaces never share vertices.
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

#include <array>
#include <cstdint>
#include <vector>

#include "renderer/radiosity/radiosity_surface.h"
#include "renderer/radiosity/shooter_groups.h"

namespace tessera::radiosity {

struct Patch {
  int surface = 0;                     // index into the input surfaces
  int sourceTriangle = 0;              // triangle of that surface the patch was cut from
  int geometry = 0;                    // triangle in PatchMesh::geometry (the Embree primitive id)
  bool back = false;                   // the back-side twin of a two-sided surface
  std::array<uint32_t, 3> vertices{};  // into PatchMesh::vertexPositions
  Imath::V3f centre{0.0f, 0.0f, 0.0f};
  Imath::V3f normal{0.0f, 0.0f, 1.0f};  // unit; the back twin's normal is flipped
  double area = 0.0;
  Imath::C3f reflectivity{0.0f, 0.0f, 0.0f};
  Imath::C3f emission{0.0f, 0.0f, 0.0f};
};

// Where the patches of one input triangle are: its grid has `divisions` sub-triangles per edge
// (0 for a degenerate triangle, which has no patches), front patches from firstFront and, when
// two-sided, back patches from firstBack (-1 otherwise), in gridPatchOffset order.
struct TriangleLayout {
  int divisions = 0;
  int firstFront = -1;
  int firstBack = -1;
};

// A vertex inside an edge that a neighbouring triangle of the same smooth surface cut more
// coarsely (a T-junction): its displayed value is (1 - t) * value[from] + t * value[to], the
// coarse side's interpolation there, so Gouraud shading stays continuous across the edge.
struct TJunction {
  uint32_t vertex = 0;
  uint32_t from = 0;
  uint32_t to = 0;
  float t = 0.0f;
};

struct PatchMesh {
  std::vector<Patch> patches;
  std::vector<Imath::V3f> vertexPositions;
  // One entry per distinct triangle in space (front and back twins share it): the patches that
  // receive light arriving at its front and at its back (-1: one-sided, the back absorbs).
  std::vector<std::array<uint32_t, 3>> geometry;
  std::vector<std::array<int, 2>> geometryPatches;
  std::vector<std::vector<TriangleLayout>> layout;  // [surface][triangle]
  std::vector<TJunction> tJunctions;
  int degenerateTriangles = 0;
  double sceneDiagonal = 0.0;  // of the bounding box, the scale for epsilons
  double patchSize = 0.0;      // the target actually used
  // Who shoots: groups of patches (shooter_groups.h); one patch each unless asked otherwise.
  ShooterGroups shooters;
};

// The area of a patch's triangle, hidden part included (Patch::area is the exposed part's).
inline double geometricArea(const PatchMesh& mesh, const Patch& patch) {
  const Imath::V3d a(mesh.vertexPositions[patch.vertices[0]]);
  const Imath::V3d b(mesh.vertexPositions[patch.vertices[1]]);
  const Imath::V3d c(mesh.vertexPositions[patch.vertices[2]]);
  return 0.5 * (b - a).cross(c - a).length();
}

// A unit tangent of the patch's plane along its first edge (any in-plane axis if that edge
// has no length in the plane): what orients a hemicube and the exposure's rays.
Imath::V3f patchTangent(const PatchMesh& mesh, const Patch& patch);

// The centroids of the patch's n x n similar sub-triangles, each standing for an equal share of
// its area (hemicube origins, exposure samples), computed in double and rounded to float.
std::vector<Imath::V3f> subTriangleCentroids(const PatchMesh& mesh, const Patch& patch, int n);

// Number of patches of an n-division grid, and the offset of sub-triangle (i, j, down) in it.
// Row j holds n - j upward and n - j - 1 downward triangles, interleaved up, down, up...
inline int gridPatchCount(int n) {
  return n * n;
}
inline int gridPatchOffset(int n, int i, int j, bool down) {
  return j * (2 * n - j) + 2 * i + (down ? 1 : 0);
}

// Throws RadiosityError naming the surface and triangle for bad indices, non-finite positions,
// reflectivity outside [0, 1), negative or non-finite emission, or too many patches.
// `patchSize` 0 means 1/16 of the bounding-box diagonal. `shooterGroup` is the side of the
// shooter groups in grid cells (groupShooters). Patch areas and centres are those of the
// patches' exposed parts (patch_exposure.h): a patch partly inside a closed object counts only
// its free part.
PatchMesh buildPatchMesh(const std::vector<RadiositySurface>& surfaces, double patchSize,
                         int64_t maxPatches, int shooterGroup = 1);

}  // namespace tessera::radiosity
