#pragma once
// One step of progressive refinement as a pure function:
//   (state, shooters) -> delta.
// Every shooter shoots the unshot radiosity it has in `state` (dB_j = rho_j dB_i F_ij A_i / A_j),
// independently of the others, so the shooters of a round can be computed on different workers;
// their contributions are summed exactly (fixed point, see round_partial.h), so any split of a
// round gives the same bytes. Applying the delta zeroes each shooter's unshot before adding what it received.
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

// Throws RadiosityError for a shooter index out of range or listed twice.
RoundDelta shootRound(const PatchMesh& mesh, const FormFactorRows& rows,
                      const RadiosityState& state, const std::vector<int>& shooters);

void applyRound(RadiosityState& state, const RoundDelta& delta);

// The `count` patches with the most unshot power (sum of channels x area), largest first, ties
// to the lower index; patches with none are never chosen.
std::vector<int> chooseShooters(const PatchMesh& mesh, const RadiosityState& state, int count);

}  // namespace tessera::radiosity
