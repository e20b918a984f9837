#include "renderer/radiosity/shooter_groups.h"

#include <algorithm>
#include <map>

#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

namespace {

// The cell of the coarse m-division grid (m = n / f) holding the fine cell (i, j, down): the
// fine centroid is at (i + 1/3, j + 1/3) or (i + 2/3, j + 2/3) in fine cells, so in thirds of a
// cell the test is exact in integers.
int coarseCell(int n, int f, int i, int j, bool down) {
  const int m = n / f;
  const int u = 3 * i + (down ? 2 : 1), v = 3 * j + (down ? 2 : 1), cell = 3 * f;
  return gridPatchOffset(m, u / cell, v / cell, u % cell + v % cell > cell);
}

bool emits(const Patch& p) {
  return p.emission.x != 0.0f || p.emission.y != 0.0f || p.emission.z != 0.0f;
}

}  // namespace

ShooterGroups groupShooters(const PatchMesh& mesh, int cellsPerSide) {
  if (cellsPerSide < 1 || (cellsPerSide & (cellsPerSide - 1)) != 0)
    throw RadiosityError("shooter groups: " + std::to_string(cellsPerSide) +
                         " cells per side, expected a power of two >= 1");
  const size_t n = mesh.patches.size();
  // Per patch its group's key (first patch of its side of its triangle, coarse cell), then ids
  // in the order of first members.
  std::vector<int64_t> key(n);
  for (size_t s = 0; s < mesh.layout.size(); ++s)
    for (const TriangleLayout& t : mesh.layout[s]) {
      if (t.divisions == 0) continue;
      const int f = std::min(cellsPerSide, t.divisions);
      for (int first : {t.firstFront, t.firstBack}) {
        if (first < 0) continue;
        for (int j = 0; j < t.divisions; ++j)
          for (int i = 0; i + j < t.divisions; ++i)
            for (bool down : {false, true}) {
              if (down && i + j == t.divisions - 1) continue;
              const int p = first + gridPatchOffset(t.divisions, i, j, down);
              key[p] = emits(mesh.patches[p]) ? -1 - static_cast<int64_t>(p)
                                              : static_cast<int64_t>(first) * (int64_t{1} << 32) +
                                                    coarseCell(t.divisions, f, i, j, down);
            }
      }
    }
  ShooterGroups out;
  out.groupOf.assign(n, -1);
  std::map<int64_t, int> idOf;
  std::vector<std::vector<uint32_t>> members;
  for (size_t p = 0; p < n; ++p) {
    const auto [it, fresh] = idOf.emplace(key[p], static_cast<int>(members.size()));
    if (fresh) members.emplace_back();
    members[it->second].push_back(static_cast<uint32_t>(p));
    out.groupOf[p] = it->second;
  }
  out.groups.resize(members.size());
  for (size_t g = 0; g < members.size(); ++g) {
    ShooterGroup& group = out.groups[g];
    group.firstMember = static_cast<uint32_t>(out.members.size());
    group.memberCount = static_cast<uint32_t>(members[g].size());
    const Patch& first = mesh.patches[members[g].front()];
    group.orientation = static_cast<int>(members[g].front());
    group.normal = first.normal;
    if (members[g].size() == 1) {
      // Exactly the patch's own values: a group of one shoots as the patch did.
      group.area = first.area;
      group.centre = first.centre;
    } else {
      Imath::V3d centre(0.0);
      for (uint32_t m : members[g]) {
        group.area += mesh.patches[m].area;
        centre += Imath::V3d(mesh.patches[m].centre) * mesh.patches[m].area;
      }
      centre /= group.area;
      group.centre = Imath::V3f(static_cast<float>(centre.x), static_cast<float>(centre.y),
                                static_cast<float>(centre.z));
    }
    out.members.insert(out.members.end(), members[g].begin(), members[g].end());
  }
  return out;
}

}  // namespace tessera::radiosity
