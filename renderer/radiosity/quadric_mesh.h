#pragma once
// Spheres and disks as triangle meshes for the radiosity solve, and the way back from a point
// of the exact surface (which the renderer traces) to a triangle of the mesh and barycentric
// coordinates on it (where the solution lives).
//
// A sphere is a latitude-longitude grid about the world y axis (the renderer's texture poles),
// a disk rings of quads about its centre; the front side is the outside of a sphere and the
// normal side of a disk. Triangles have edges of about the requested length, so the patch
// mesher makes about one patch of each.
#include <Imath/ImathVec.h>

#include <array>
#include <cstdint>
#include <vector>

namespace tessera::radiosity {

struct QuadricMesh {
  enum class Kind { kSphere, kDisk } kind = Kind::kSphere;
  Imath::V3f centre{0, 0, 0};
  float radius = 0;
  Imath::V3f normal{0, 0, 1}, axisU{1, 0, 0}, axisV{0, 1, 0};  // disk: normal and in-plane axes
  int rings = 0, segments = 0;
  std::vector<Imath::V3f> positions;
  std::vector<std::array<uint32_t, 3>> triangles;  // front side faces (p1 - p0) x (p2 - p0)
};

// `edge`: the wanted triangle edge (the solve's patch size). Throws RadiosityError for a
// non-positive radius or edge, or a degenerate disk normal.
QuadricMesh meshSphere(const Imath::V3f& centre, float radius, double edge);
QuadricMesh meshDisk(const Imath::V3f& centre, const Imath::V3f& normal, float radius, double edge);

// The triangle of `mesh` under `p` (a point on or near the exact surface) and barycentric (u, v)
// on it, p = (1 - u - v) p0 + u p1 + v p2, clamped into the triangle.
struct QuadricMeshPoint {
  int triangle = 0;
  float u = 0, v = 0;
};
QuadricMeshPoint locateOnQuadric(const QuadricMesh& mesh, const Imath::V3f& p);

}  // namespace tessera::radiosity
