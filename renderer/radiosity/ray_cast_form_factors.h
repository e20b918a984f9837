#pragma once
// Ray-cast form factors (Wallace, Elmquist and Haines 1989). For a source patch i and every
// receiver j, the form factor from a receiver point to the source is summed over sample points on
// the source, each standing for a disk of the area dA of its piece of the source:
//   F_{dj->i} = sum_s V(x_j, y_s) cos(phi_j) cos(phi_i) dA_s / (pi r^2 + dA_s).
// The dA_s in the denominator is the finite-area (disk) correction: exact for a disk seen
// face-on, and it keeps nearby receivers from blowing up as r -> 0. Visibility is one Embree
// occlusion ray per sample. The shooter's row then follows by reciprocity, F_ij = F_ji A_j / A_i.
//
// The source is cut into k x k similar sub-triangles (k^2 = ray_samples) whose centroids are the
// samples: stratified, deterministic, and each disk has exactly the area it stands for. Two
// refinements keep rows summing to 1 next to shared edges and corners, where the integrand varies
// fastest: a piece of the source closer to the receiver point than about its own size is split
// in four, recursively (Wallace's adaptive source subdivision); and a receiver is split the
// same way while it is that close to the source, so near receivers are not judged by their
// centre alone.
#include <Imath/ImathVec.h>

#include <array>
#include <vector>

#include "renderer/radiosity/form_factor_calculator.h"

namespace tessera::radiosity {

class RayCastFormFactors : public FormFactorCalculator {
 public:
  // `samples` is rounded down to a square number, at least 1.
  RayCastFormFactors(const PatchScene& scene, int samples);
  void computeRow(int shooter, FormFactorRow& row) const override;

  // F from the point `receiver` with unit normal `receiverNormal` to patch `source`.
  double pointToPatch(const Imath::V3f& receiver, const Imath::V3f& receiverNormal,
                      int source) const;

  int samplesPerSource() const { return side_ * side_; }

 private:
  using Triangle = std::array<Imath::V3d, 3>;
  // Split a source piece when r^2 < kSplitRatio * its area, at most kMaxSplits times.
  static constexpr double kSplitRatio = 8.0;
  static constexpr int kMaxSplits = 4;

  // The side x side similar sub-triangles of a patch, in grid order.
  std::vector<Triangle> gridTriangles(int patch, int side) const;
  double pointToPieces(const Imath::V3f& x, const Imath::V3f& normal, const Patch& source,
                       const std::vector<Triangle>& pieces) const;
  // The mean form factor from a piece of a receiver to the source, the piece split in four
  // (recursively) while its distance to the source is below about its own size.
  double receiverPieceToSource(const Triangle& piece, double area, const Imath::V3f& normal,
                               const Patch& source, double sourceRadius,
                               const std::vector<Triangle>& pieces, int splitsLeft) const;
  double pointToPiece(const Imath::V3d& x, const Imath::V3d& normal, const Imath::V3d& sourceNormal,
                      const Triangle& piece, double area, int splitsLeft) const;

  const PatchScene& scene_;
  int side_ = 1;
};

}  // namespace tessera::radiosity
