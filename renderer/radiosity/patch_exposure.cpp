#include "renderer/radiosity/patch_exposure.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "renderer/radiosity/patch_scene.h"

namespace tessera::radiosity {

namespace {

float nearDistance(const PatchMesh& mesh, const Patch& patch) {
  // As the hemicube's rays, a near distance relative to the patch size, at any scene scale; and
  // at least a few float steps of the coordinates, which a sample rounded to float can sit below
  // a tilted plane by (its own triangle's back would otherwise enclose it).
  double extent = 0.0;
  for (uint32_t v : patch.vertices)
    for (int k = 0; k < 3; ++k)
      extent = std::max(extent, std::abs(static_cast<double>(mesh.vertexPositions[v][k])));
  return static_cast<float>(
      std::max(1e-4 * std::sqrt(geometricArea(mesh, patch)), 64.0 * 1.2e-7 * extent));
}

struct Exposure {
  double fraction = 1.0;
  Imath::V3f centre;
};

Exposure exposureOf(const PatchScene& scene, const Patch& patch, int n) {
  const PatchMesh& mesh = scene.mesh();
  const Imath::V3f t = patchTangent(mesh, patch);
  const float tNear = nearDistance(mesh, patch);
  std::vector<Imath::V3f> freePoints = subTriangleCentroids(mesh, patch, n);
  const size_t total = freePoints.size();
  std::erase_if(freePoints, [&](const Imath::V3f& p) {
    return enclosedPoint(scene, p, patch.normal, t, tNear);
  });
  Exposure e;
  e.centre = patch.centre;
  const size_t free = freePoints.size();
  if (free == total) return e;
  e.fraction = std::max(0.5, static_cast<double>(free)) / static_cast<double>(total);
  if (free == 0) return e;
  // The free sample nearest the free points' mean: the mean itself can fall inside the object
  // when the free part surrounds it (a table leg standing in the middle of a patch).
  Imath::V3d mean(0.0, 0.0, 0.0);
  for (const Imath::V3f& p : freePoints) mean += Imath::V3d(p);
  mean /= static_cast<double>(free);
  double best = std::numeric_limits<double>::infinity();
  for (const Imath::V3f& p : freePoints) {
    const double d = (Imath::V3d(p) - mean).length2();
    if (d < best) {
      best = d;
      e.centre = p;
    }
  }
  return e;
}

}  // namespace

bool enclosedPoint(const PatchScene& scene, const Imath::V3f& p, const Imath::V3f& n,
                   const Imath::V3f& t, float tNear) {
  if (scene.firstHit(p, n, tNear) != PatchScene::kBackOfOneSided) return false;
  // Eight nearly grazing rays, 85 degrees from the normal, 45 degrees apart around it.
  const Imath::V3f s = n.cross(t);
  const float cosTilt = 0.08715574f, sinTilt = 0.9961947f, h = 0.70710678f;
  const float around[8][2] = {{1, 0}, {h, h}, {0, 1}, {-h, h}, {-1, 0}, {-h, -h}, {0, -1}, {h, -h}};
  for (const auto& a : around) {
    const Imath::V3f d = n * cosTilt + (t * a[0] + s * a[1]) * sinTilt;
    if (scene.firstHit(p, d, tNear) != PatchScene::kBackOfOneSided) return false;
  }
  return true;
}

bool enclosedOnPatch(const PatchScene& scene, const Patch& patch, const Imath::V3f& p) {
  return enclosedPoint(scene, p, patch.normal, patchTangent(scene.mesh(), patch),
                       nearDistance(scene.mesh(), patch));
}

void applyPatchExposure(PatchMesh& mesh, int samplesPerSide) {
  if (mesh.patches.empty()) return;
  const int n = std::max(1, samplesPerSide);
  std::vector<Exposure> exposure(mesh.patches.size());
  {
    const PatchScene scene(mesh);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, mesh.patches.size(), 16),
                      [&](const tbb::blocked_range<size_t>& range) {
                        for (size_t i = range.begin(); i != range.end(); ++i) {
                          exposure[i] = exposureOf(scene, mesh.patches[i], n);
                          // An edge crosses the patch: its free share sets B = power / area,
                          // so resolve it 4x finer (a sampling error of 1/32 would be 20% of a
                          // patch 15% free).
                          if (exposure[i].fraction < 1.0)
                            exposure[i] = exposureOf(scene, mesh.patches[i], 2 * n);
                        }
                      });
  }
  for (size_t i = 0; i < mesh.patches.size(); ++i) {
    if (exposure[i].fraction >= 1.0) continue;
    mesh.patches[i].area *= exposure[i].fraction;
    mesh.patches[i].centre = exposure[i].centre;
  }
}

}  // namespace tessera::radiosity
