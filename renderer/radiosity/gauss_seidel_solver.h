#pragma once
// The full-matrix solver: all form-factor rows are computed once, then Gauss-Seidel sweeps of
// the gathering form B_k = E_k + rho_k sum_j F_kj B_j run until the largest change in a sweep is
// below tolerance * (largest emission), or max_iterations is reached (then the report says so).
// For scenes up to a few thousand patches; the matrix costs N^2 floats.
#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/radiosity_settings.h"
#include "renderer/radiosity/radiosity_state.h"
#include "renderer/radiosity/solve_report.h"

namespace tessera::radiosity {

// Solves B_k = S_k + rho_k sum_j F_kj B_j with the source S = initial.radiosity (E, plus rho H
// from point lights). The returned state has no unshot radiosity; `direct` is
// initial.direct + rho_k sum_j F_kj E_j. Throws RadiosityError when the mesh has more than
// settings.maxMatrixPatches patches.
RadiosityState solveGaussSeidel(const PatchMesh& mesh, const FormFactorRows& rows,
                                const RadiositySettings& settings, RadiosityState initial,
                                SolveReport& report);

}  // namespace tessera::radiosity
