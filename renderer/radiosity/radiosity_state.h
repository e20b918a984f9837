#pragma once
// The state progressive refinement carries between shooting rounds, per patch and channel.
// `unshotEmission` is the part of `unshot` that is still the patch's own emission: when it is
// shot, what the receivers get is direct light, and it is added to `direct` as well as to
// `radiosity`. So direct light from emitters is known separately (for the hybrid integrator)
// whatever order the shots come in.
#include <vector>

#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/rgb.h"

namespace tessera::radiosity {

struct RadiosityState {
  std::vector<RgbD> radiosity;       // B, W/m^2
  std::vector<RgbD> unshot;          // received (or emitted) but not yet shot on
  std::vector<RgbD> unshotEmission;  // the own-emission part of unshot
  std::vector<RgbD> direct;          // B received from emission shots

  // B = unshot = E, direct = 0. With `pointIrradiance` (per patch, from point lights), the
  // reflected rho H is added to B and unshot and counts as direct; unshotEmission stays E.
  static RadiosityState initial(const PatchMesh& mesh,
                                const std::vector<RgbD>& pointIrradiance = {});
};

// Sum over patches and channels of unshot * area (W).
double unshotPower(const PatchMesh& mesh, const RadiosityState& state);
// Sum over patches and channels of E * area (W).
double emittedPower(const PatchMesh& mesh);

}  // namespace tessera::radiosity
