#include "renderer/radiosity/ray_cast_form_factors.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tessera::radiosity {

RayCastFormFactors::RayCastFormFactors(const PatchScene& scene, int samples) : scene_(scene) {
  side_ = std::max(1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(samples)))));
}

std::vector<RayCastFormFactors::Triangle> RayCastFormFactors::gridTriangles(int patch,
                                                                            int n) const {
  const PatchMesh& mesh = scene_.mesh();
  const Patch& p = mesh.patches[patch];
  const Imath::V3d a(mesh.vertexPositions[p.vertices[0]]);
  const Imath::V3d b(mesh.vertexPositions[p.vertices[1]]);
  const Imath::V3d c(mesh.vertexPositions[p.vertices[2]]);
  auto at = [&](int i, int j) {
    return a + (b - a) * (static_cast<double>(i) / n) + (c - a) * (static_cast<double>(j) / n);
  };
  std::vector<Triangle> pieces;
  pieces.reserve(static_cast<size_t>(n) * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i + j < n; ++i) {
      pieces.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
      if (i + j < n - 1) pieces.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return pieces;
}

double RayCastFormFactors::pointToPiece(const Imath::V3d& x, const Imath::V3d& normal,
                                        const Imath::V3d& sourceNormal, const Triangle& piece,
                                        double area, int splitsLeft) const {
  const Imath::V3d y = (piece[0] + piece[1] + piece[2]) / 3.0;
  const Imath::V3d d = y - x;
  const double r2 = d.length2();
  if (splitsLeft > 0 && r2 < kSplitRatio * area) {
    const Imath::V3d m01 = (piece[0] + piece[1]) * 0.5, m12 = (piece[1] + piece[2]) * 0.5,
                     m20 = (piece[2] + piece[0]) * 0.5;
    const double quarter = 0.25 * area;
    return pointToPiece(x, normal, sourceNormal, {piece[0], m01, m20}, quarter, splitsLeft - 1) +
           pointToPiece(x, normal, sourceNormal, {m01, piece[1], m12}, quarter, splitsLeft - 1) +
           pointToPiece(x, normal, sourceNormal, {m20, m12, piece[2]}, quarter, splitsLeft - 1) +
           pointToPiece(x, normal, sourceNormal, {m01, m12, m20}, quarter, splitsLeft - 1);
  }
  if (!(r2 > 0.0)) return 0.0;
  const double r = std::sqrt(r2);
  const double cosReceiver = normal.dot(d) / r;
  const double cosSource = -sourceNormal.dot(d) / r;
  if (cosReceiver <= 0.0 || cosSource <= 0.0) return 0.0;
  // Relative margins on the unnormalised segment: scale-free, and they skip both end patches.
  const Imath::V3f origin(static_cast<float>(x.x), static_cast<float>(x.y),
                          static_cast<float>(x.z));
  const Imath::V3f dir(static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z));
  if (scene_.occluded(origin, dir, 1e-4f, 1.0f - 1e-4f)) return 0.0;
  return cosReceiver * cosSource * area / (std::numbers::pi * r2 + area);
}

double RayCastFormFactors::pointToPieces(const Imath::V3f& x, const Imath::V3f& normal,
                                         const Patch& source,
                                         const std::vector<Triangle>& pieces) const {
  // The pieces tile the whole triangle; where it is hidden the visibility rays say so.
  const double area = geometricArea(scene_.mesh(), source) / static_cast<double>(pieces.size());
  double sum = 0.0;
  for (const Triangle& piece : pieces)
    sum += pointToPiece(Imath::V3d(x), Imath::V3d(normal), Imath::V3d(source.normal), piece, area,
                        kMaxSplits);
  return sum;
}

double RayCastFormFactors::pointToPatch(const Imath::V3f& receiver,
                                        const Imath::V3f& receiverNormal, int source) const {
  return pointToPieces(receiver, receiverNormal, scene_.mesh().patches[source],
                       gridTriangles(source, side_));
}

double RayCastFormFactors::receiverPieceToSource(const Triangle& piece, double area,
                                                 const Imath::V3f& normal, const Patch& source,
                                                 double sourceRadius,
                                                 const std::vector<Triangle>& pieces,
                                                 int splitsLeft) const {
  const Imath::V3d c = (piece[0] + piece[1] + piece[2]) / 3.0;
  // Distance to the nearest part of the source, roughly: to its centre less its radius.
  const double gap = std::max(0.0, (c - Imath::V3d(source.centre)).length() - sourceRadius);
  if (splitsLeft > 0 && gap * gap < kSplitRatio * area) {
    const Imath::V3d m01 = (piece[0] + piece[1]) * 0.5, m12 = (piece[1] + piece[2]) * 0.5,
                     m20 = (piece[2] + piece[0]) * 0.5;
    const double quarter = 0.25 * area;
    const int left = splitsLeft - 1;
    return 0.25 * (receiverPieceToSource({piece[0], m01, m20}, quarter, normal, source,
                                         sourceRadius, pieces, left) +
                   receiverPieceToSource({m01, piece[1], m12}, quarter, normal, source,
                                         sourceRadius, pieces, left) +
                   receiverPieceToSource({m20, m12, piece[2]}, quarter, normal, source,
                                         sourceRadius, pieces, left) +
                   receiverPieceToSource({m01, m12, m20}, quarter, normal, source, sourceRadius,
                                         pieces, left));
  }
  const Imath::V3f x(static_cast<float>(c.x), static_cast<float>(c.y), static_cast<float>(c.z));
  return pointToPieces(x, normal, source, pieces);
}

void RayCastFormFactors::computeRow(int shooter, FormFactorRow& row) const {
  const PatchMesh& mesh = scene_.mesh();
  const Patch& source = mesh.patches[shooter];
  const std::vector<Triangle> pieces = gridTriangles(shooter, side_);
  double sourceRadius = 0.0;
  for (uint32_t v : source.vertices)
    sourceRadius = std::max(
        sourceRadius, (Imath::V3d(mesh.vertexPositions[v]) - Imath::V3d(source.centre)).length());
  std::vector<double> values(mesh.patches.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, mesh.patches.size(), 64),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t j = range.begin(); j != range.end(); ++j) {
                        if (static_cast<int>(j) == shooter) continue;
                        const Patch& receiver = mesh.patches[j];
                        // A_j F_ji, the receiver's integral of the point-to-source factor, over
                        // the shooter's exposed area (where the power it shoots comes from) is
                        // the share of that power j receives. A partly hidden receiver (exposed
                        // area below its triangle's, patch_exposure.h) is taken at its free
                        // centre: its integral over the triangle rests on a few points, which
                        // resolve neither side of the hidden part's edge.
                        const double whole = geometricArea(mesh, receiver);
                        if (receiver.area < whole) {
                          values[j] =
                              pointToPieces(receiver.centre, receiver.normal, source, pieces) *
                              receiver.area / source.area;
                          continue;
                        }
                        const double toSource = receiverPieceToSource(
                            gridTriangles(static_cast<int>(j), 1).front(), whole, receiver.normal,
                            source, sourceRadius, pieces, kMaxSplits);
                        values[j] = toSource * whole / source.area;
                      }
                    });
  row.toPatch.assign(mesh.patches.size(), 0.0f);
  double total = 0.0;
  for (size_t j = 0; j < values.size(); ++j) {
    row.toPatch[j] = static_cast<float>(values[j]);
    total += row.toPatch[j];
  }
  // Not measured directly: what the receivers do not account for.
  row.escaped = 1.0 - total;
}

}  // namespace tessera::radiosity
