#pragma once
// A finished radiosity solve: everything a renderer needs to shade with it and nothing else, so
// it is small (patches x RGB) and can travel with tile tasks (see solution_serialization.h).
//
// Per patch: B (total exitance), E (emission), and B_direct, the part of B delivered by shots of
// emitted light, i.e. the first bounce of direct light, rho_k sum_j F_kj E_j. Hence
//   B_indirect = B - E - B_direct
// is the exitance due to light that was reflected at least once before reaching the patch: the
// hybrid integrator traces direct light itself and adds only B_indirect, so direct light is never
// counted twice. Per vertex, both B and B_indirect are averaged over the adjacent patches,
// weighted by area (Gouraud display).
#include <Imath/ImathColor.h>

#include <array>
#include <cstdint>
#include <vector>

#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/radiosity_state.h"
#include "renderer/radiosity/solve_report.h"

namespace tessera::radiosity {

struct RadiositySolution {
  uint64_t key = 0;  // solutionKey() of the inputs
  SolveReport report;

  std::vector<std::array<uint32_t, 3>> patchVertices;
  std::vector<Imath::C3f> patchRadiosity;
  std::vector<Imath::C3f> patchEmission;
  std::vector<Imath::C3f> patchDirect;
  std::vector<Imath::C3f> patchReflectivity;
  // Cohen et al.'s ambient term for display of an unconverged progressive solution, with
  // f = report.landedFraction for scenes that light escapes (Cohen's closed room: f = 1):
  // f (sum unshot A / sum A) / (1 - f area-mean rho), per channel; add rho_k * ambient to B_k.
  Imath::C3f ambient{0.0f, 0.0f, 0.0f};

  std::vector<Imath::C3f> vertexRadiosity;
  std::vector<Imath::C3f> vertexIndirect;
  std::vector<std::vector<TriangleLayout>> layout;  // [surface][triangle]

  size_t patchCount() const { return patchRadiosity.size(); }
  // B - E - B_direct, never negative (rounding of a converged solve can leave -1e-7 E).
  Imath::C3f patchIndirect(size_t patch) const;
};

RadiositySolution makeSolution(const PatchMesh& mesh, const RadiosityState& state,
                               const SolveReport& report, uint64_t key);

}  // namespace tessera::radiosity
