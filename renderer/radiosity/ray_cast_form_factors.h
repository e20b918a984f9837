#pragma once
// Ray-cast form factors (Wallace, Elmquist and Haines 1989). For a source patch i and every
// receiver j, the form factor from the receiver's centre to the source is summed over sample
// points on the source, each standing for a disk of area A_i / n:
//   F_{dj->i} = sum_s V(x_j, y_s) cos(phi_j) cos(phi_i) (A_i / n) / (pi r^2 + A_i / n).
// The A_i / n in the denominator is the finite-area (disk) correction: it is exact for a disk
// seen face-on and keeps nearby receivers from blowing up as r -> 0. Visibility is one Embree
// occlusion ray per sample. The shooter's row then follows by reciprocity, F_ij = F_ji A_j / A_i.
//
// Samples are the centroids of the source's n = k x k similar sub-triangles (stratified and
// deterministic), so every sample's disk has exactly the area it stands for.
#include <Imath/ImathVec.h>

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
  // The sample points of a patch (centroids of its side x side sub-triangles).
  std::vector<Imath::V3f> samplePoints(int patch) const;

 private:
  double pointToSamples(const Imath::V3f& receiver, const Imath::V3f& receiverNormal,
                        const Patch& source, const std::vector<Imath::V3f>& points) const;
  const PatchScene& scene_;
  int side_ = 1;
};

}  // namespace tessera::radiosity
