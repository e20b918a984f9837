#pragma once
// One step of progressive refinement as a pure function:
//   (state, shooters) -> delta.
// Shooters are the mesh's shooter groups (one patch each unless grouped, shooter_groups.h).
// Every shooter shoots the unshot radiosity it has in `state` (dB_j = rho_j dB_i F_ij A_i / A_j,
// with dB_i and A_i its members' area-weighted mean unshot radiosity and their summed area),
// independently of the others, so the shooters of a round can be computed on different workers;
// their contributions are summed exactly (fixed point, see round_partial.h), so any split of a
// round gives the same bytes. Applying the delta zeroes each shooter's members' unshot before
// adding what they received.
#include <vector>

#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/radiosity_state.h"

namespace tessera::radiosity {

// Where one shot's power went, W per channel: leaving = incident + escaped, and
// reflected = rho-weighted incident (what the receivers add to their unshot power).
struct ShotEnergy {
  RgbD leaving{0.0};
  RgbD incident{0.0};
  RgbD escaped{0.0};
  RgbD reflected{0.0};
};

struct RoundDelta {
  std::vector<int> shooters;
  std::vector<RgbD> received;        // per patch, added to B and to unshot
  std::vector<RgbD> receivedDirect;  // the part of `received` that was shot emission
  std::vector<ShotEnergy> energy;    // per shooter, in shooter order
};

// Throws RadiosityError for a shooter (group) index out of range or listed twice.
RoundDelta shootRound(const PatchMesh& mesh, const FormFactorRows& rows,
                      const RadiosityState& state, const std::vector<int>& shooters);

void applyRound(const PatchMesh& mesh, RadiosityState& state, const RoundDelta& delta);

// The `count` shooter groups with the most unshot power (sum over members of the sum of
// channels x area), largest first, ties to the lower index; groups with none are never chosen.
std::vector<int> chooseShooters(const PatchMesh& mesh, const RadiosityState& state, int count);

}  // namespace tessera::radiosity
