#include "renderer/radiosity/hemicube.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "renderer/radiosity/patch_exposure.h"

namespace tessera::radiosity {

namespace {

// A unit tangent frame around the patch normal, from the patch's first edge, so the hemicube's
// orientation is a property of the geometry and the patch index (and the same at any scale).
void tangentFrame(const PatchMesh& mesh, int patchIndex, int turnIndex, Imath::V3f& t,
                  Imath::V3f& b) {
  const Patch& patch = mesh.patches[patchIndex];
  const Imath::V3f t0 = patchTangent(mesh, patch);
  const Imath::V3f b0 = patch.normal.cross(t0);
  // Turn each hemicube about the normal by its own angle (golden-ratio sequence over the
  // hemicube index). Aligned hemicubes on a regular patch grid alias the same way everywhere and
  // the errors add up (1.5% on opposed squares at 64 pixels); turned ones average out.
  const double turns = std::fmod(0.6180339887498949 * turnIndex, 1.0);
  const double angle = 2.0 * std::numbers::pi * turns;
  const float c = static_cast<float>(std::cos(angle)), s = static_cast<float>(std::sin(angle));
  t = t0 * c + b0 * s;
  b = patch.normal.cross(t);
}

}  // namespace

std::vector<HemicubeFormFactors::Pixel> HemicubeFormFactors::buildPixels(int resolution) {
  std::vector<Pixel> pixels;
  const int half = resolution / 2;
  pixels.reserve(static_cast<size_t>(resolution) * resolution * 3);
  const double cell = 2.0 / resolution;
  const double cellArea = cell * cell;
  const double pi = std::numbers::pi;
  // Top face z = 1: dF = dA / (pi (x^2 + y^2 + 1)^2).
  for (int iy = 0; iy < resolution; ++iy) {
    for (int ix = 0; ix < resolution; ++ix) {
      const double x = -1.0 + (ix + 0.5) * cell, y = -1.0 + (iy + 0.5) * cell;
      const double d = x * x + y * y + 1.0;
      pixels.push_back({Imath::V3f(static_cast<float>(x), static_cast<float>(y), 1.0f),
                        cellArea / (pi * d * d)});
    }
  }
  // Side faces at unit distance: dF = z dA / (pi (u^2 + z^2 + 1)^2), u across, z up.
  const float signs[2] = {1.0f, -1.0f};
  for (int axis = 0; axis < 2; ++axis) {
    for (float sign : signs) {
      for (int iz = 0; iz < half; ++iz) {
        for (int iu = 0; iu < resolution; ++iu) {
          const double u = -1.0 + (iu + 0.5) * cell, z = (iz + 0.5) * cell;
          const double d = u * u + z * z + 1.0;
          const Imath::V3f direction =
              axis == 0 ? Imath::V3f(sign, static_cast<float>(u), static_cast<float>(z))
                        : Imath::V3f(static_cast<float>(u), sign, static_cast<float>(z));
          pixels.push_back({direction, z * cellArea / (pi * d * d)});
        }
      }
    }
  }
  double total = 0.0;
  for (const Pixel& p : pixels) total += p.deltaFormFactor;
  for (Pixel& p : pixels) p.deltaFormFactor /= total;
  return pixels;
}

HemicubeFormFactors::HemicubeFormFactors(const PatchScene& scene, int resolution,
                                         int originsPerSide)
    : scene_(scene), originsPerSide_(std::max(1, originsPerSide)) {
  // The rays are shared among the origins: each hemicube has 1/side of the resolution, so the
  // cost of a row does not depend on the number of origins.
  const int sub = std::max(2, (resolution / originsPerSide_) & ~1);
  pixels_ = buildPixels(sub);
  const PatchMesh& mesh = scene.mesh();
  if (originsPerSide_ > 1 && mesh.shooters.size() < mesh.patches.size())
    wholePixels_ = buildPixels(resolution);
}

std::vector<Imath::V3f> HemicubeFormFactors::origins(int shooter) const {
  const PatchMesh& mesh = scene_.mesh();
  const ShooterGroup& group = mesh.shooters.groups[shooter];
  const int n = originsPerSide_;
  // A group of patches shoots one whole hemicube from its centre: spreading the rays over its
  // members' centres (each ray from another) rendered the Cornell box further from Cycles.
  if (n == 1 || group.memberCount > 1) return {group.centre};
  const Patch& patch = mesh.patches[*mesh.shooters.begin(shooter)];
  // Each origin stands for an equal share of the area. On a partly hidden patch
  // (patch_exposure.h) the origins inside the object would shoot into it and lose their share
  // of the power: only the free ones shoot (the free centre if none is).
  std::vector<Imath::V3f> points = subTriangleCentroids(mesh, patch, n);
  if (patch.area < geometricArea(mesh, patch)) {
    std::erase_if(points, [&](const Imath::V3f& p) { return enclosedOnPatch(scene_, patch, p); });
    if (points.empty()) points.push_back(patch.centre);
  }
  return points;
}

void HemicubeFormFactors::computeRow(int shooter, FormFactorRow& row) const {
  const PatchMesh& mesh = scene_.mesh();
  const ShooterGroup& group = mesh.shooters.groups[shooter];
  const Imath::V3f n = group.normal;
  // Rays start on the shooter's plane; a near distance relative to its size skips the shooter
  // itself at grazing angles at any scene scale.
  const float tNear = static_cast<float>(1e-4 * std::sqrt(group.area));
  const std::vector<Imath::V3f> from = origins(shooter);
  // A group shoots one whole hemicube; a patch's origins (however many are free) share one.
  const std::vector<Pixel>& pixels =
      originsPerSide_ > 1 && group.memberCount > 1 ? wholePixels_ : pixels_;
  const size_t perOrigin = pixels.size();
  std::vector<Imath::V3f> tangents(from.size()), bitangents(from.size());
  for (size_t o = 0; o < from.size(); ++o)
    tangentFrame(mesh, group.orientation, static_cast<int>(shooter * from.size() + o), tangents[o],
                 bitangents[o]);

  std::vector<int> seen(perOrigin * from.size());
  // Packets of 16 consecutive pixels of one hemicube (neighbours on a face: coherent rays).
  const size_t packetsPerOrigin = (perOrigin + PatchScene::kPacket - 1) / PatchScene::kPacket;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, packetsPerOrigin * from.size(), 64),
                    [&](const tbb::blocked_range<size_t>& range) {
                      Imath::V3f dirs[PatchScene::kPacket];
                      for (size_t p = range.begin(); p != range.end(); ++p) {
                        const size_t o = p / packetsPerOrigin;
                        const size_t first = (p % packetsPerOrigin) * PatchScene::kPacket;
                        const int count = static_cast<int>(
                            std::min<size_t>(PatchScene::kPacket, perOrigin - first));
                        for (int k = 0; k < count; ++k) {
                          const Imath::V3f& d = pixels[first + k].direction;
                          dirs[k] = tangents[o] * d.x + bitangents[o] * d.y + n * d.z;
                        }
                        scene_.firstHits(from[o], dirs, count, tNear, &seen[o * perOrigin + first]);
                      }
                    });
  // Summed in pixel order, so the row does not depend on how the pixels were scheduled.
  const double weight = 1.0 / static_cast<double>(from.size());
  std::vector<double> sums(mesh.patches.size(), 0.0);
  double escaped = 0.0;
  for (size_t k = 0; k < seen.size(); ++k) {
    const double f = pixels[k % perOrigin].deltaFormFactor * weight;
    if (seen[k] >= 0 && mesh.shooters.groupOf[seen[k]] != shooter)
      sums[seen[k]] += f;
    else
      escaped += f;
  }
  row.toPatch.resize(sums.size());
  for (size_t j = 0; j < sums.size(); ++j) row.toPatch[j] = static_cast<float>(sums[j]);
  row.escaped = escaped;
}

}  // namespace tessera::radiosity
