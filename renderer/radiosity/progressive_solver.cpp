#include "renderer/radiosity/progressive_solver.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

namespace {
// Rows computed ahead per batch: at least kRowLookahead, and kRoundsAhead rounds' worth, so a
// solve waits for its threads a few times rather than once a round (on a loaded machine a
// round's wait for a descheduled thread cost more than its rows) without computing many rows
// that the solve will not need.
constexpr int kRowLookahead = 16;
constexpr int kRoundsAhead = 8;

double maxReflectivity(const PatchMesh& mesh) {
  double m = 0.0;
  for (const Patch& p : mesh.patches)
    m = std::max({m, double(p.reflectivity.x), double(p.reflectivity.y), double(p.reflectivity.z)});
  return m;
}
}  // namespace

ProgressiveRounds::ProgressiveRounds(const PatchMesh& mesh, const RadiositySettings& settings,
                                     RadiosityState initial)
    : mesh_(mesh), settings_(settings) {
  progress_.state = std::move(initial);
  progress_.emitted = unshotPower(mesh_, progress_.state);
  progress_.unshot = progress_.emitted;
}

ProgressiveRounds::ProgressiveRounds(const PatchMesh& mesh, const RadiositySettings& settings,
                                     ProgressiveProgress progress)
    : mesh_(mesh), settings_(settings), progress_(std::move(progress)) {
  if (progress_.state.unshot.size() != mesh_.patches.size())
    throw RadiosityError(
        fmt::format("progressive refinement: saved state has {} patches, the "
                    "mesh {}",
                    progress_.state.unshot.size(), mesh_.patches.size()));
}

bool ProgressiveRounds::done() const {
  return progress_.stopped || progress_.emitted <= 0.0 ||
         progress_.unshot <= settings_.shootingThreshold * progress_.emitted ||
         progress_.shots >= settings_.maxShots;
}

std::vector<int> ProgressiveRounds::nextShooters() const {
  if (done()) return {};
  const int64_t left = settings_.maxShots - progress_.shots;
  const int count =
      static_cast<int>(std::min<int64_t>(shootersPerRound(settings_, mesh_.shooters.size()), left));
  return chooseShooters(mesh_, progress_.state, count);
}

void ProgressiveRounds::apply(const RoundDelta& delta) {
  applyRound(mesh_, progress_.state, delta);
  for (const ShotEnergy& e : delta.energy) {
    progress_.shotPower += channelSum(e.leaving);
    progress_.landedPower += channelSum(e.incident);
  }
  progress_.shots += static_cast<int64_t>(delta.shooters.size());
  ++progress_.rounds;
  progress_.unshot = unshotPower(mesh_, progress_.state);
  if (!std::isfinite(progress_.unshot))
    throw RadiosityError(fmt::format(
        "progressive refinement: the unshot power became {} after {} shots; the form factors "
        "are not finite (check the geometry for degenerate or overlapping patches)",
        progress_.unshot, progress_.shots));
  // Rows that sum above 1 (ray casting with too few samples) and rho near 1 can make the
  // unshot power grow; stop before it overflows.
  if (progress_.unshot > 1e6 * progress_.emitted) progress_.stopped = true;
  // No patch left with unshot power: nothing more to shoot.
  if (!done() && nextShooters().empty()) progress_.stopped = true;
}

double ProgressiveRounds::unshotFraction() const {
  return progress_.emitted > 0.0 ? progress_.unshot / progress_.emitted : 0.0;
}

SolveReport ProgressiveRounds::report() const {
  SolveReport report;
  report.solver = RadiositySolver::kProgressive;
  report.method = settings_.method;
  report.patches = mesh_.patches.size();
  report.maxReflectivity = maxReflectivity(mesh_);
  report.shots = progress_.shots;
  report.rounds = progress_.rounds;
  if (progress_.shotPower > 0.0)
    report.landedFraction = std::clamp(progress_.landedPower / progress_.shotPower, 0.0, 1.0);
  if (progress_.emitted <= 0.0) {
    report.converged = true;
    report.message = "no patch emits and no light reaches one: the radiosity is zero everywhere";
    return report;
  }
  report.unshotFraction = unshotFraction();
  report.converged = progress_.unshot <= settings_.shootingThreshold * progress_.emitted;
  if (report.converged) {
    report.message = fmt::format(
        "progressive refinement converged: {} shots, unshot power {:.3g}% of emitted "
        "(threshold {:.3g}%)",
        report.shots, 100.0 * report.unshotFraction, 100.0 * settings_.shootingThreshold);
    return report;
  }
  report.message = fmt::format(
      "progressive refinement stopped before converging: {} shots (max_shots = {}), unshot "
      "power still {:.3g}% of emitted (threshold {:.3g}%)",
      report.shots, settings_.maxShots, 100.0 * report.unshotFraction,
      100.0 * settings_.shootingThreshold);
  if (report.maxReflectivity > 0.95)
    report.message += fmt::format(
        "; the largest reflectivity is {:.4g}, and reflectivity near 1 converges slowly "
        "(each bounce keeps that fraction): raise max_shots or shooting_threshold, or lower "
        "the reflectivity",
        report.maxReflectivity);
  if (progress_.unshot > 1e6 * progress_.emitted)
    report.message +=
        "; the unshot power grew instead of falling (form factor rows sum "
        "above 1: raise ray_samples or use the hemicube)";
  return report;
}

void shootRounds(ProgressiveRounds& solve, const PatchMesh& mesh, const FormFactorRows& rows,
                 const std::function<bool()>& keepGoing, const RoundObserver& observer) {
  while (!solve.done()) {
    const std::vector<int> shooters = solve.nextShooters();
    // Rows dominate the cost and the next shooters are nearly always among those with the most
    // unshot power now: compute their rows in parallel ahead of the (serial) shots. Rows are
    // deterministic, so the solution does not depend on this.
    if (!rows.isCached(shooters.front()))
      rows.prefetch(chooseShooters(
          mesh, solve.progress().state,
          std::max(kRoundsAhead * static_cast<int>(shooters.size()), kRowLookahead)));
    solve.apply(shootRound(mesh, rows, solve.progress().state, shooters));
    const ProgressiveProgress& now = solve.progress();
    if (observer && now.unshot <= 1e6 * now.emitted) observer(now.state, now.shots);
    if (!keepGoing()) return;
  }
}

RadiosityState solveProgressive(const PatchMesh& mesh, const FormFactorRows& rows,
                                const RadiositySettings& settings, RadiosityState initial,
                                SolveReport& report, const RoundObserver& observer) {
  ProgressiveRounds solve(mesh, settings, std::move(initial));
  shootRounds(
      solve, mesh, rows, [] { return true; }, observer);
  const SolveReport stepped = solve.report();
  const FormFactorMethod method = report.method;
  report = stepped;
  report.method = method;
  report.rowsComputed = rows.rowsComputed();
  if (!report.converged) spdlog::warn("radiosity: {}", report.message);
  return solve.takeState();
}

}  // namespace tessera::radiosity
