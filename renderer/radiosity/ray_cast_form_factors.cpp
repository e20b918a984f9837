#include "renderer/radiosity/ray_cast_form_factors.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tessera::radiosity {

RayCastFormFactors::RayCastFormFactors(const PatchScene& scene, int samples) : scene_(scene) {
  side_ = std::max(1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(samples)))));
}

std::vector<Imath::V3f> RayCastFormFactors::samplePoints(int patch) const {
  const PatchMesh& mesh = scene_.mesh();
  const Patch& p = mesh.patches[patch];
  const Imath::V3d a(mesh.vertexPositions[p.vertices[0]]);
  const Imath::V3d b(mesh.vertexPositions[p.vertices[1]]);
  const Imath::V3d c(mesh.vertexPositions[p.vertices[2]]);
  const int n = side_;
  std::vector<Imath::V3f> points;
  points.reserve(static_cast<size_t>(n) * n);
  // Centroids of the up triangles (i, j) and down triangles of the n x n grid, in grid units.
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i + j < n; ++i) {
      auto at = [&](double u, double v) {
        const Imath::V3d q = a + (b - a) * (u / n) + (c - a) * (v / n);
        return Imath::V3f(static_cast<float>(q.x), static_cast<float>(q.y),
                          static_cast<float>(q.z));
      };
      points.push_back(at(i + 1.0 / 3.0, j + 1.0 / 3.0));
      if (i + j < n - 1) points.push_back(at(i + 2.0 / 3.0, j + 2.0 / 3.0));
    }
  }
  return points;
}

double RayCastFormFactors::pointToSamples(const Imath::V3f& x, const Imath::V3f& nx,
                                          const Patch& source,
                                          const std::vector<Imath::V3f>& points) const {
  const double diskArea = source.area / static_cast<double>(points.size());
  const double pi = std::numbers::pi;
  double sum = 0.0;
  for (const Imath::V3f& y : points) {
    const Imath::V3d d = Imath::V3d(y) - Imath::V3d(x);
    const double r2 = d.length2();
    if (!(r2 > 0.0)) continue;
    const double r = std::sqrt(r2);
    const double cosReceiver = Imath::V3d(nx).dot(d) / r;
    const double cosSource = -Imath::V3d(source.normal).dot(d) / r;
    if (cosReceiver <= 0.0 || cosSource <= 0.0) continue;
    // Relative margins on the unnormalised segment: scale-free, and they skip both end patches.
    const Imath::V3f dir(static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z));
    if (scene_.occluded(x, dir, 1e-4f, 1.0f - 1e-4f)) continue;
    sum += cosReceiver * cosSource * diskArea / (pi * r2 + diskArea);
  }
  return sum;
}

double RayCastFormFactors::pointToPatch(const Imath::V3f& receiver,
                                        const Imath::V3f& receiverNormal, int source) const {
  return pointToSamples(receiver, receiverNormal, scene_.mesh().patches[source],
                        samplePoints(source));
}

void RayCastFormFactors::computeRow(int shooter, FormFactorRow& row) const {
  const PatchMesh& mesh = scene_.mesh();
  const Patch& source = mesh.patches[shooter];
  const std::vector<Imath::V3f> points = samplePoints(shooter);
  row.toPatch.assign(mesh.patches.size(), 0.0f);
  std::vector<double> values(mesh.patches.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, mesh.patches.size(), 64),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t j = range.begin(); j != range.end(); ++j) {
                        if (static_cast<int>(j) == shooter) continue;
                        const Patch& receiver = mesh.patches[j];
                        const double toSource =
                            pointToSamples(receiver.centre, receiver.normal, source, points);
                        values[j] = toSource * receiver.area / source.area;
                      }
                    });
  double total = 0.0;
  for (size_t j = 0; j < values.size(); ++j) {
    row.toPatch[j] = static_cast<float>(values[j]);
    total += row.toPatch[j];
  }
  // Not measured directly: what the receivers do not account for.
  row.escaped = 1.0 - total;
}

}  // namespace tessera::radiosity
