#include "renderer/radiosity/gauss_seidel_solver.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

RadiosityState solveGaussSeidel(const PatchMesh& mesh, const FormFactorRows& rows,
                                const RadiositySettings& settings, RadiosityState initial,
                                SolveReport& report) {
  const size_t n = mesh.patches.size();
  report.solver = RadiositySolver::kGaussSeidel;
  report.patches = n;
  if (n > static_cast<size_t>(settings.maxMatrixPatches))
    throw RadiosityError(fmt::format(
        "radiosity: Gauss-Seidel stores the full matrix and the mesh has {} patches, above "
        "max_matrix_patches = {}; use the progressive solver or a larger patch_size",
        n, settings.maxMatrixPatches));
  std::vector<std::shared_ptr<const FormFactorRow>> matrix(n);
  // Rows are independent; each is deterministic, so computing them in parallel is safe.
  tbb::parallel_for(size_t{0}, n, [&](size_t k) { matrix[k] = rows.row(static_cast<int>(k)); });

  RadiosityState state = std::move(initial);
  // The source term of each patch: its emission plus the reflected point-light irradiance.
  const std::vector<RgbD> source = state.radiosity;
  double maxEmission = 0.0;
  for (const RgbD& e : source) maxEmission = std::max({maxEmission, e.x, e.y, e.z});
  for (const Patch& p : mesh.patches)
    report.maxReflectivity = std::max({report.maxReflectivity, double(p.reflectivity.x),
                                       double(p.reflectivity.y), double(p.reflectivity.z)});
  for (size_t k = 0; k < n; ++k) {
    RgbD gathered(0.0);
    for (size_t j = 0; j < n; ++j)
      gathered += toRgbD(mesh.patches[j].emission) * matrix[k]->toPatch[j];
    state.direct[k] += times(toRgbD(mesh.patches[k].reflectivity), gathered);
    state.unshot[k] = state.unshotEmission[k] = RgbD(0.0);
  }
  if (maxEmission <= 0.0) {
    report.converged = true;
    report.message = "no patch emits and no light reaches one: the radiosity is zero everywhere";
    report.rowsComputed = rows.rowsComputed();
    return state;
  }
  const double limit = settings.tolerance * maxEmission;
  double change = 0.0;
  while (report.iterations < settings.maxIterations) {
    change = 0.0;
    for (size_t k = 0; k < n; ++k) {
      const std::vector<float>& f = matrix[k]->toPatch;
      RgbD gathered(0.0);
      for (size_t j = 0; j < n; ++j)
        if (f[j] != 0.0f) gathered += state.radiosity[j] * f[j];
      const RgbD updated = source[k] + times(toRgbD(mesh.patches[k].reflectivity), gathered);
      const RgbD d = updated - state.radiosity[k];
      change = std::max({change, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
      state.radiosity[k] = updated;
    }
    ++report.iterations;
    if (!std::isfinite(change))
      throw RadiosityError(fmt::format(
          "radiosity: Gauss-Seidel produced a non-finite value in sweep {}; the form factors "
          "are not finite (check the geometry for degenerate patches)",
          report.iterations));
    if (change <= limit) break;
  }
  report.lastChange = change / maxEmission;
  report.converged = change <= limit;
  report.rowsComputed = rows.rowsComputed();
  if (report.converged) {
    report.message = fmt::format(
        "Gauss-Seidel converged: {} sweeps over {} patches, last change {:.3g} of the largest "
        "emission (tolerance {:.3g})",
        report.iterations, n, report.lastChange, settings.tolerance);
  } else {
    report.message = fmt::format(
        "Gauss-Seidel stopped before converging: {} sweeps (max_iterations), last change {:.3g} "
        "of the largest emission (tolerance {:.3g})",
        report.iterations, report.lastChange, settings.tolerance);
    if (report.maxReflectivity > 0.95)
      report.message += fmt::format(
          "; the largest reflectivity is {:.4g}, and reflectivity near 1 converges slowly: "
          "raise max_iterations or the tolerance, or lower the reflectivity",
          report.maxReflectivity);
    spdlog::warn("radiosity: {}", report.message);
  }
  return state;
}

}  // namespace tessera::radiosity
