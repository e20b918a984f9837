#pragma once
// Hemicube form factors (Cohen and Greenberg 1985). A half cube of side 2 sits on the shooter's
// centre, its top face at unit height along the normal; each pixel carries the precomputed delta
// form factor of its solid angle, cos(phi_i) cos(phi_pixel) dA / (pi r^2), and F_ij is the sum
// over the pixels through which patch j is the nearest thing seen.
//
// Visibility per pixel is one Embree ray through the pixel centre instead of rasterising the
// patches onto the five faces. That is the same point sampling as a z-buffer, but with exact
// nearest-depth per pixel, no clipping of patches that cross the hemicube's base plane, and a
// cost of O(res^2 log N) per shooter rather than O(N + covered pixels): for scenes of many
// thousands of patches the ray version is both simpler and faster, and it shares the BVH with the
// ray-cast method.
#include <Imath/ImathVec.h>

#include <vector>

#include "renderer/radiosity/form_factor_calculator.h"

namespace tessera::radiosity {

class HemicubeFormFactors : public FormFactorCalculator {
 public:
  // One pixel: the direction through its centre in the patch frame (z along the normal) and its
  // delta form factor. The deltas are normalised to sum to exactly 1 (the continuous sum is 1;
  // the pixel-centre rule is off by O(1/res^2)), so a shot never creates or loses energy.
  struct Pixel {
    Imath::V3f direction;
    double deltaFormFactor;
  };

  // `originsPerSide` > 1 places originsPerSide^2 hemicubes of resolution / originsPerSide
  // pixels each at the centroids of the shooter's similar sub-triangles and averages them: the
  // same number of rays, but the shooter's area is integrated instead of point-sampled at its
  // centre, which is what patch-level reciprocity needs next to shared edges. A shooter group of
  // several patches (shooter_groups.h) shoots one hemicube of the whole resolution from its
  // centre.
  HemicubeFormFactors(const PatchScene& scene, int resolution, int originsPerSide = 1);
  void computeRow(int shooter, FormFactorRow& row) const override;

  // The pixels of the top face then the four side faces (each resolution x resolution / 2).
  // The per-origin table in use is pixels().
  static std::vector<Pixel> buildPixels(int resolution);
  const std::vector<Pixel>& pixels() const { return pixels_; }

 private:
  std::vector<Imath::V3f> origins(int shooter) const;
  const PatchScene& scene_;
  int originsPerSide_ = 1;
  std::vector<Pixel> pixels_;
  std::vector<Pixel> wholePixels_;  // at the whole resolution, for groups when origins > 1
};

}  // namespace tessera::radiosity
