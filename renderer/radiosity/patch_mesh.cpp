#include "renderer/radiosity/patch_mesh.h"

#include <Imath/ImathBox.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <tuple>

#include "renderer/radiosity/patch_exposure.h"
#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

namespace {

using Imath::V3d;

std::string where(const std::vector<RadiositySurface>& surfaces, size_t s) {
  return "radiosity surface " + std::to_string(s) + " '" + surfaces[s].name + "'";
}

void checkChannel(const std::string& at, const char* field, const char* channel, float value,
                  bool isReflectivity) {
  bool ok = std::isfinite(value) && value >= 0.0f && (!isReflectivity || value < 1.0f);
  if (!ok)
    throw RadiosityError(
        at + ": " + field + "." + channel + " = " + std::to_string(value) +
        (isReflectivity ? ", expected a value in [0, 1)" : ", expected a finite value >= 0"));
}

void checkMaterial(const std::vector<RadiositySurface>& surfaces, size_t s) {
  const RadiositySurface& surface = surfaces[s];
  const std::string at = where(surfaces, s);
  const char* names[3] = {"r", "g", "b"};
  for (int c = 0; c < 3; ++c) {
    checkChannel(at, "reflectivity", names[c], surface.reflectivity[c], true);
    checkChannel(at, "emission", names[c], surface.emission[c], false);
  }
}

// Vertices shared between triangles whose normals differ by less than 30 degrees.
constexpr double kCreaseCosine = 0.8660254037844387;

// Vertices are keyed by their exact float bits within one side of one surface.
struct VertexKey {
  int surface;
  bool back;
  uint32_t bits[3];
  bool operator<(const VertexKey& o) const {
    if (surface != o.surface) return surface < o.surface;
    if (back != o.back) return back < o.back;
    return std::memcmp(bits, o.bits, sizeof(bits)) < 0;
  }
};

// A point of the subdivision grid. Points on an input edge are computed from the edge's two
// endpoints in a canonical order, so the neighbouring triangle produces the same float bits
// and the two share the vertex.
V3d gridPoint(const V3d& a, const V3d& b, const V3d& c, int n, int i, int j) {
  auto onEdge = [n](const V3d& p, const V3d& q, int k) {
    bool pFirst = std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z);
    return pFirst ? p + (q - p) * (static_cast<double>(k) / n)
                  : q + (p - q) * (static_cast<double>(n - k) / n);
  };
  if (j == 0) return onEdge(a, b, i);
  if (i == 0) return onEdge(a, c, j);
  if (i + j == n) return onEdge(b, c, j);
  return a + (b - a) * (static_cast<double>(i) / n) + (c - a) * (static_cast<double>(j) / n);
}

Imath::V3f toV3f(const V3d& v) {
  return Imath::V3f(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
}

}  // namespace

Imath::V3f patchTangent(const PatchMesh& mesh, const Patch& patch) {
  Imath::V3f edge =
      mesh.vertexPositions[patch.vertices[1]] - mesh.vertexPositions[patch.vertices[0]];
  edge -= patch.normal * edge.dot(patch.normal);
  if (edge.length() <= 0.0f) {
    edge = std::abs(patch.normal.x) < 0.9f ? Imath::V3f(1, 0, 0) : Imath::V3f(0, 1, 0);
    edge -= patch.normal * edge.dot(patch.normal);
  }
  return edge.normalized();
}

std::vector<Imath::V3f> subTriangleCentroids(const PatchMesh& mesh, const Patch& patch, int n) {
  const V3d a(mesh.vertexPositions[patch.vertices[0]]);
  const V3d b(mesh.vertexPositions[patch.vertices[1]]);
  const V3d c(mesh.vertexPositions[patch.vertices[2]]);
  auto at = [&](double u, double v) { return toV3f(a + (b - a) * (u / n) + (c - a) * (v / n)); };
  std::vector<Imath::V3f> points;
  points.reserve(static_cast<size_t>(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i + j < n; ++i) {
      points.push_back(at(i + 1.0 / 3.0, j + 1.0 / 3.0));
      if (i + j < n - 1) points.push_back(at(i + 2.0 / 3.0, j + 2.0 / 3.0));
    }
  return points;
}

PatchMesh buildPatchMesh(const std::vector<RadiositySurface>& surfaces, double patchSize,
                         int64_t maxPatches, int shooterGroup) {
  PatchMesh mesh;
  Imath::Box3d bounds;
  for (size_t s = 0; s < surfaces.size(); ++s) {
    checkMaterial(surfaces, s);
    const RadiositySurface& surface = surfaces[s];
    for (size_t v = 0; v < surface.positions.size(); ++v) {
      const Imath::V3f& p = surface.positions[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw RadiosityError(where(surfaces, s) + ": position " + std::to_string(v) +
                             " is not finite");
    }
    for (size_t t = 0; t < surface.triangles.size(); ++t) {
      for (uint32_t index : surface.triangles[t]) {
        if (index >= surface.positions.size())
          throw RadiosityError(where(surfaces, s) + ": triangle " + std::to_string(t) +
                               " uses vertex " + std::to_string(index) + ", expected < " +
                               std::to_string(surface.positions.size()));
        const Imath::V3f& p = surface.positions[index];
        bounds.extendBy(V3d(p.x, p.y, p.z));
      }
    }
  }
  mesh.sceneDiagonal = bounds.isEmpty() ? 0.0 : (bounds.max - bounds.min).length();
  if (patchSize <= 0.0) patchSize = mesh.sceneDiagonal / 16.0;
  mesh.patchSize = patchSize;

  // Per position, the vertices made there so far with the normal of the triangle that made each:
  // a triangle shares one only within the crease angle, so a box's faces keep their own
  // radiosity at its edges while a finely tessellated curved surface stays smooth.
  struct SharedVertex {
    Imath::V3d normal;
    uint32_t id;
  };
  std::map<VertexKey, std::vector<SharedVertex>> vertexIds;
  auto vertexId = [&](int s, bool back, const Imath::V3f& p, const Imath::V3d& normal) {
    VertexKey key{s, back, {}};
    std::memcpy(key.bits, &p.x, sizeof(key.bits));
    auto& candidates = vertexIds[key];
    for (const SharedVertex& v : candidates)
      if (v.normal.dot(normal) >= kCreaseCosine) return v.id;
    const auto id = static_cast<uint32_t>(mesh.vertexPositions.size());
    mesh.vertexPositions.push_back(p);
    candidates.push_back({normal, id});
    return id;
  };

  // The grid vertices along every input edge, per side of a surface, to find T-junctions where
  // neighbouring triangles were cut into different numbers of divisions.
  struct EdgeRun {
    Imath::V3d normal;
    std::vector<uint32_t> ids;  // from the edge's canonical first endpoint to its last
  };
  using EdgeKey = std::array<uint32_t, 8>;
  std::map<EdgeKey, std::vector<EdgeRun>> edges;
  auto recordEdge = [&](int s, bool back, const Imath::V3f& p, const Imath::V3f& q,
                        std::vector<uint32_t> ids, const Imath::V3d& normal) {
    EdgeKey key{static_cast<uint32_t>(s), back ? 1u : 0u};
    std::array<uint32_t, 3> pb, qb;
    std::memcpy(pb.data(), &p.x, sizeof(pb));
    std::memcpy(qb.data(), &q.x, sizeof(qb));
    if (qb < pb) {
      std::swap(pb, qb);
      std::reverse(ids.begin(), ids.end());
    }
    std::copy(pb.begin(), pb.end(), key.begin() + 2);
    std::copy(qb.begin(), qb.end(), key.begin() + 5);
    edges[key].push_back({normal, std::move(ids)});
  };

  int64_t patchCount = 0;
  mesh.layout.resize(surfaces.size());
  for (size_t s = 0; s < surfaces.size(); ++s) {
    const RadiositySurface& surface = surfaces[s];
    mesh.layout[s].resize(surface.triangles.size());
    for (size_t t = 0; t < surface.triangles.size(); ++t) {
      const auto& tri = surface.triangles[t];
      auto load = [&](int k) {
        const Imath::V3f& p = surface.positions[tri[k]];
        return V3d(p.x, p.y, p.z);
      };
      const V3d a = load(0), b = load(1), c = load(2);
      const V3d cross = (b - a).cross(c - a);
      const double area = 0.5 * cross.length();
      // Relative to the edge lengths, so the test is the same at any scene scale.
      double longest = std::max({(b - a).length(), (c - b).length(), (a - c).length()});
      if (!(area > 1e-12 * longest * longest)) {
        ++mesh.degenerateTriangles;
        continue;
      }
      // A power of two, so the divisions of any two neighbours divide each other: every vertex of
      // the coarser side is also one of the finer, and the T-junction constraints below make
      // Gouraud shading exactly continuous across the edge (quadtree-style subdivision).
      const double cells = std::min(std::ceil(longest / patchSize - 1e-9), 1e6);
      int n = 1;
      while (n < cells) n *= 2;
      const int sides = surface.twoSided ? 2 : 1;
      patchCount += static_cast<int64_t>(gridPatchCount(n)) * sides;
      if (patchCount > maxPatches)
        throw RadiosityError(
            where(surfaces, s) + ": triangle " + std::to_string(t) +
            " brings the patch count above max_patches = " + std::to_string(maxPatches) +
            "; raise patch_size (now " + std::to_string(patchSize) + ")");
      const V3d normal = cross / (2.0 * area);
      TriangleLayout& layout = mesh.layout[s][t];
      layout.divisions = n;
      for (int side = 0; side < sides; ++side) {
        const bool back = side == 1;
        (back ? layout.firstBack : layout.firstFront) = static_cast<int>(mesh.patches.size());
        // Grid vertex ids of this side, row by row.
        std::vector<uint32_t> ids;
        ids.reserve(static_cast<size_t>(n + 1) * (n + 2) / 2);
        std::vector<int> rowStart(n + 2, 0);
        for (int j = 0; j <= n; ++j) {
          rowStart[j] = static_cast<int>(ids.size());
          for (int i = 0; i + j <= n; ++i)
            ids.push_back(
                vertexId(static_cast<int>(s), back, toV3f(gridPoint(a, b, c, n, i, j)), normal));
        }
        auto grid = [&](int i, int j) { return ids[rowStart[j] + i]; };
        {
          std::vector<uint32_t> ab, ac, bc;
          for (int k = 0; k <= n; ++k) {
            ab.push_back(grid(k, 0));
            ac.push_back(grid(0, k));
            bc.push_back(grid(n - k, k));
          }
          const auto& pos = surface.positions;
          recordEdge(static_cast<int>(s), back, pos[tri[0]], pos[tri[1]], ab, normal);
          recordEdge(static_cast<int>(s), back, pos[tri[0]], pos[tri[2]], ac, normal);
          recordEdge(static_cast<int>(s), back, pos[tri[1]], pos[tri[2]], bc, normal);
        }
        auto addPatch = [&](uint32_t v0, uint32_t v1, uint32_t v2) {
          Patch patch;
          patch.surface = static_cast<int>(s);
          patch.sourceTriangle = static_cast<int>(t);
          patch.back = back;
          // The back twin winds the other way, so its vertices also face its own normal.
          patch.vertices =
              back ? std::array<uint32_t, 3>{v0, v2, v1} : std::array<uint32_t, 3>{v0, v1, v2};
          const Imath::V3f& p0 = mesh.vertexPositions[v0];
          const Imath::V3f& p1 = mesh.vertexPositions[v1];
          const Imath::V3f& p2 = mesh.vertexPositions[v2];
          const V3d d0(p0.x, p0.y, p0.z), d1(p1.x, p1.y, p1.z), d2(p2.x, p2.y, p2.z);
          patch.area = geometricArea(mesh, patch);
          patch.centre = toV3f((d0 + d1 + d2) / 3.0);
          patch.normal = toV3f(back ? -normal : normal);
          patch.reflectivity = surface.reflectivity;
          patch.emission = surface.emission;
          if (!back) {
            patch.geometry = static_cast<int>(mesh.geometry.size());
            mesh.geometry.push_back({v0, v1, v2});
            mesh.geometryPatches.push_back({static_cast<int>(mesh.patches.size()), -1});
          } else {
            // Twins are created in the same order as the front patches.
            const int twin =
                layout.firstFront + static_cast<int>(mesh.patches.size()) - layout.firstBack;
            patch.geometry = mesh.patches[twin].geometry;
            mesh.geometryPatches[patch.geometry][1] = static_cast<int>(mesh.patches.size());
          }
          mesh.patches.push_back(patch);
        };
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i + j < n; ++i) {
            addPatch(grid(i, j), grid(i + 1, j), grid(i, j + 1));
            if (i + j < n - 1) addPatch(grid(i + 1, j), grid(i + 1, j + 1), grid(i, j + 1));
          }
        }
      }
    }
  }
  for (const auto& [key, runs] : edges) {
    for (const EdgeRun& fine : runs) {
      // The coarsest neighbour on this edge that shares the fine side's vertices (same crease).
      const EdgeRun* coarse = nullptr;
      for (const EdgeRun& other : runs)
        if (other.ids.size() < fine.ids.size() && other.normal.dot(fine.normal) >= kCreaseCosine &&
            (!coarse || other.ids.size() < coarse->ids.size()))
          coarse = &other;
      if (!coarse) continue;
      const size_t nf = fine.ids.size() - 1, nc = coarse->ids.size() - 1;
      for (size_t k = 1; k < nf; ++k) {
        const size_t scaled = k * nc;  // position k / nf along the edge, in coarse cells * nf
        const size_t cell = scaled / nf, rest = scaled % nf;
        if (rest == 0) continue;  // on a coarse vertex: the same point, already shared
        mesh.tJunctions.push_back({fine.ids[k], coarse->ids[cell], coarse->ids[cell + 1],
                                   static_cast<float>(static_cast<double>(rest) / nf)});
      }
    }
  }
  // Exposure first: a group's centre and power come from its members' exposed areas.
  applyPatchExposure(mesh);
  mesh.shooters = groupShooters(mesh, shooterGroup);
  return mesh;
}

}  // namespace tessera::radiosity
