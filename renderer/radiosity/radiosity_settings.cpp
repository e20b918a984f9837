#include "renderer/radiosity/radiosity_settings.h"

#include <algorithm>
#include <cmath>

#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

namespace {
void require(bool ok, const std::string& field, const std::string& expected, double got) {
  if (!ok)
    throw RadiosityError("radiosity settings: " + field + " = " + std::to_string(got) +
                         ", expected " + expected);
}
}  // namespace

void validate(const RadiositySettings& s) {
  require(std::isfinite(s.patchSize) && s.patchSize >= 0.0, "patch_size", "a finite value >= 0",
          s.patchSize);
  require(s.method == FormFactorMethod::kHemicube || s.method == FormFactorMethod::kRayCast,
          "form_factor_method", "hemicube or ray-cast", static_cast<double>(s.method));
  require(
      s.hemicubeResolution >= 2 && s.hemicubeResolution % 2 == 0 && s.hemicubeResolution <= 8192,
      "hemicube_resolution", "an even number in [2, 8192]", s.hemicubeResolution);
  require(s.hemicubeOrigins >= 1 && s.hemicubeOrigins <= 16 &&
              s.hemicubeOrigins * 2 <= s.hemicubeResolution,
          "hemicube_origins", "a number in [1, 16], at most hemicube_resolution / 2",
          s.hemicubeOrigins);
  require(s.raySamples >= 1 && s.raySamples <= 65536, "ray_samples", "a number in [1, 65536]",
          s.raySamples);
  require(s.solver == RadiositySolver::kProgressive || s.solver == RadiositySolver::kGaussSeidel,
          "solver", "progressive or gauss-seidel", static_cast<double>(s.solver));
  require(
      std::isfinite(s.shootingThreshold) && s.shootingThreshold > 0.0 && s.shootingThreshold < 1.0,
      "shooting_threshold", "a fraction in (0, 1)", s.shootingThreshold);
  require(s.maxShots >= 1, "max_shots", ">= 1", static_cast<double>(s.maxShots));
  require(
      s.shooterGroup >= 1 && s.shooterGroup <= 16 && (s.shooterGroup & (s.shooterGroup - 1)) == 0,
      "shooter_group", "a power of two in [1, 16]", s.shooterGroup);
  if (s.shooterGroup > 1 && s.solver != RadiositySolver::kProgressive)
    throw RadiosityError("radiosity settings: shooter_group = " + std::to_string(s.shooterGroup) +
                         " needs the progressive solver (Gauss-Seidel gathers at every patch)");
  if (s.shooterGroup > 1 && s.method != FormFactorMethod::kHemicube)
    throw RadiosityError("radiosity settings: shooter_group = " + std::to_string(s.shooterGroup) +
                         " needs hemicube form factors (ray casting shoots from single patches)");
  require(s.shootersPerRound >= 0, "shooters_per_round", ">= 0 (0: from the patch count)",
          s.shootersPerRound);
  require(std::isfinite(s.tolerance) && s.tolerance > 0.0, "tolerance", "a finite value > 0",
          s.tolerance);
  require(s.maxIterations >= 1, "max_iterations", ">= 1", s.maxIterations);
  require(s.maxMatrixPatches >= 1, "max_matrix_patches", ">= 1", s.maxMatrixPatches);
  require(s.maxPatches >= 1, "max_patches", ">= 1", static_cast<double>(s.maxPatches));
}

int shootersPerRound(const RadiositySettings& settings, size_t patches) {
  if (settings.shootersPerRound > 0) return settings.shootersPerRound;
  constexpr size_t kPatchesPerShooter = 32, kFewest = 16, kMost = 1024;
  return static_cast<int>(std::clamp(patches / kPatchesPerShooter, kFewest, kMost));
}

std::string toString(FormFactorMethod method) {
  return method == FormFactorMethod::kHemicube ? "hemicube" : "ray-cast";
}

std::string toString(RadiositySolver solver) {
  return solver == RadiositySolver::kProgressive ? "progressive" : "gauss-seidel";
}

}  // namespace tessera::radiosity
