#pragma once
// Progressive refinement (Cohen, Chen, Wallace, Greenberg 1988): repeatedly shoot the patches
// with the most unshot power until the unshot power is below shooting_threshold of the emitted
// power, or the shot cap is reached (then the report says so and why). Rounds of
// shooters_per_round shooters go through shootRound.
//
// ProgressiveRounds is the same solve one round at a time, for a farm master that ships each
// round to workers and applies the merged delta: the choice of shooters and the stopping rule
// are the same code in both, so a farm solve gives the same bits as a local one.
#include <functional>

#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/radiosity_settings.h"
#include "renderer/radiosity/radiosity_state.h"
#include "renderer/radiosity/shooting_round.h"
#include "renderer/radiosity/solve_report.h"

namespace tessera::radiosity {

// Called after every round with the state and the number of shots so far (display snapshots).
using RoundObserver = std::function<void(const RadiosityState&, int64_t shots)>;

// Where a progressive solve stands between rounds (what a farm master keeps durable).
struct ProgressiveProgress {
  RadiosityState state;
  int64_t shots = 0;
  int64_t rounds = 0;
  double emitted = 0.0;      // unshot power of the initial state
  double unshot = 0.0;       // unshot power now
  double shotPower = 0.0;    // sum over shots of the power that left the shooter
  double landedPower = 0.0;  // of that, what reached a patch
  bool stopped = false;      // no shooter left, or the unshot power grew past recovery
};

class ProgressiveRounds {
 public:
  // Starts from `initial` (RadiosityState::initial); the threshold is relative to its unshot
  // power, which is the emitted power plus what point lights delivered.
  ProgressiveRounds(const PatchMesh& mesh, const RadiositySettings& settings,
                    RadiosityState initial);
  // Resumes from saved progress.
  ProgressiveRounds(const PatchMesh& mesh, const RadiositySettings& settings,
                    ProgressiveProgress progress);

  bool done() const;
  // The next round's shooters; empty once done().
  std::vector<int> nextShooters() const;
  // Applies the delta of the round nextShooters() named. Throws RadiosityError when the unshot
  // power stops being finite.
  void apply(const RoundDelta& delta);

  const ProgressiveProgress& progress() const { return progress_; }
  // Unshot power / emitted power (0 when nothing emits).
  double unshotFraction() const;
  // The report of the solve so far (final once done()).
  SolveReport report() const;
  RadiosityState takeState() { return std::move(progress_.state); }

 private:
  const PatchMesh& mesh_;
  RadiositySettings settings_;
  ProgressiveProgress progress_;
};

// Shoots rounds of `solve` until it is done or `keepGoing()`, asked after every round, says
// stop, computing the next shooters' rows in parallel ahead of the serial shots. A farm worker
// shoots a solve's first rounds this way before the farm takes over from the progress.
void shootRounds(ProgressiveRounds& solve, const PatchMesh& mesh, const FormFactorRows& rows,
                 const std::function<bool()>& keepGoing, const RoundObserver& observer = {});

RadiosityState solveProgressive(const PatchMesh& mesh, const FormFactorRows& rows,
                                const RadiositySettings& settings, RadiosityState initial,
                                SolveReport& report, const RoundObserver& observer = {});

}  // namespace tessera::radiosity
