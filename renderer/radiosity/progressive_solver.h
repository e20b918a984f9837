#pragma once
// Progressive refinement (Cohen, Chen, Wallace, Greenberg 1988): repeatedly shoot the patches
// with the most unshot power until the unshot power is below shooting_threshold of the emitted
// power, or the shot cap is reached (then the report says so and why). Rounds of
// shooters_per_round shooters go through shootRound, so a farm can run the same steps as tasks.
#include <functional>

#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/radiosity_settings.h"
#include "renderer/radiosity/radiosity_state.h"
#include "renderer/radiosity/solve_report.h"

namespace tessera::radiosity {

// Called after every round with the state and the number of shots so far (display snapshots).
using RoundObserver = std::function<void(const RadiosityState&, int64_t shots)>;

// Starts from `initial` (RadiosityState::initial); the threshold is relative to its unshot power,
// which is the emitted power plus what point lights delivered.
RadiosityState solveProgressive(const PatchMesh& mesh, const FormFactorRows& rows,
                                const RadiositySettings& settings, RadiosityState initial,
                                SolveReport& report, const RoundObserver& observer = {});

}  // namespace tessera::radiosity
