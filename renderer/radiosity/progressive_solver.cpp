#include "renderer/radiosity/progressive_solver.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/shooting_round.h"

namespace tessera::radiosity {

namespace {
// Rows computed ahead per batch: a few per core keeps every core busy without computing many
// rows that the solve will not need.
constexpr int kRowLookahead = 16;

double maxReflectivity(const PatchMesh& mesh) {
  double m = 0.0;
  for (const Patch& p : mesh.patches)
    m = std::max({m, double(p.reflectivity.x), double(p.reflectivity.y), double(p.reflectivity.z)});
  return m;
}
}  // namespace

RadiosityState solveProgressive(const PatchMesh& mesh, const FormFactorRows& rows,
                                const RadiositySettings& settings, RadiosityState initial,
                                SolveReport& report, const RoundObserver& observer) {
  RadiosityState state = std::move(initial);
  report.solver = RadiositySolver::kProgressive;
  report.patches = mesh.patches.size();
  report.maxReflectivity = maxReflectivity(mesh);
  const double emitted = unshotPower(mesh, state);
  if (emitted <= 0.0) {
    report.converged = true;
    report.message = "no patch emits and no light reaches one: the radiosity is zero everywhere";
    return state;
  }
  const double target = settings.shootingThreshold * emitted;
  double unshot = unshotPower(mesh, state);
  while (unshot > target && report.shots < settings.maxShots) {
    const int64_t left = settings.maxShots - report.shots;
    const int count = static_cast<int>(std::min<int64_t>(settings.shootersPerRound, left));
    const std::vector<int> shooters = chooseShooters(mesh, state, count);
    if (shooters.empty()) break;
    // Rows dominate the cost and the next shooters are nearly always among those with the most
    // unshot power now: compute their rows in parallel ahead of the (serial) shots. Rows are
    // deterministic, so the solution does not depend on this.
    if (!rows.isCached(shooters.front()))
      rows.prefetch(chooseShooters(mesh, state, std::max(count, kRowLookahead)));
    applyRound(state, shootRound(mesh, rows, state, shooters));
    report.shots += static_cast<int64_t>(shooters.size());
    ++report.rounds;
    unshot = unshotPower(mesh, state);
    if (!std::isfinite(unshot))
      throw RadiosityError(fmt::format(
          "progressive refinement: the unshot power became {} after {} shots; the form factors "
          "are not finite (check the geometry for degenerate or overlapping patches)",
          unshot, report.shots));
    // Rows that sum above 1 (ray casting with too few samples) and rho near 1 can make the
    // unshot power grow; stop before it overflows.
    if (unshot > 1e6 * emitted) break;
    if (observer) observer(state, report.shots);
  }
  report.unshotFraction = unshot / emitted;
  report.converged = unshot <= target;
  report.rowsComputed = rows.rowsComputed();
  if (report.converged) {
    report.message = fmt::format(
        "progressive refinement converged: {} shots, unshot power {:.3g}% of emitted "
        "(threshold {:.3g}%)",
        report.shots, 100.0 * report.unshotFraction, 100.0 * settings.shootingThreshold);
  } else {
    report.message = fmt::format(
        "progressive refinement stopped before converging: {} shots (max_shots = {}), unshot "
        "power still {:.3g}% of emitted (threshold {:.3g}%)",
        report.shots, settings.maxShots, 100.0 * report.unshotFraction,
        100.0 * settings.shootingThreshold);
    if (report.maxReflectivity > 0.95)
      report.message += fmt::format(
          "; the largest reflectivity is {:.4g}, and reflectivity near 1 converges slowly "
          "(each bounce keeps that fraction): raise max_shots or shooting_threshold, or lower "
          "the reflectivity",
          report.maxReflectivity);
    if (unshot > 1e6 * emitted)
      report.message +=
          "; the unshot power grew instead of falling (form factor rows sum "
          "above 1: raise ray_samples or use the hemicube)";
    spdlog::warn("radiosity: {}", report.message);
  }
  return state;
}

}  // namespace tessera::radiosity
