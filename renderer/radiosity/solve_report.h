#pragma once
// How a radiosity solve went, in numbers and in one sentence for the log and the render plan.
#include <cstdint>
#include <string>

#include "renderer/radiosity/radiosity_settings.h"

namespace tessera::radiosity {

struct SolveReport {
  RadiositySolver solver = RadiositySolver::kProgressive;
  FormFactorMethod method = FormFactorMethod::kHemicube;
  bool converged = false;
  uint64_t patches = 0;
  int64_t shots = 0;       // progressive: shots taken (k per round of k shooters)
  int64_t rounds = 0;      // progressive: shooting rounds
  int64_t iterations = 0;  // Gauss-Seidel: sweeps
  uint64_t rowsComputed = 0;
  uint64_t raysTraced = 0;
  // Progressive: unshot power / emitted power at the end (0 for Gauss-Seidel).
  double unshotFraction = 0.0;
  // Progressive: the fraction of the power shot so far that reached a patch (the rest escaped
  // an open scene or met the back of a one-sided patch); 1 before the first shot. The ambient
  // term takes the unshot power to land in the same proportion.
  double landedFraction = 1.0;
  // Gauss-Seidel: the last sweep's largest change of B relative to the largest emission.
  double lastChange = 0.0;
  double maxReflectivity = 0.0;
  std::string message;
};

}  // namespace tessera::radiosity
