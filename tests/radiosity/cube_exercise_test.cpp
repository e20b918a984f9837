// Hearn & Baker exercise 14-28: the inside of a cube whose one inside face is a light, against
// the answer computed from the analytic face-to-face form factors (opposite 0.19982, adjacent
// 0.20004), within 1%.
#include <gtest/gtest.h>

#include <cmath>

#include "analytic_form_factors.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "test_scenes.h"

namespace tessera::radiosity::testing {
namespace {

// Faces of closedBox: 0 floor, 1 ceiling (the light), 2-5 walls. Solves the six-face system
// B_k = E_k + rho sum_j F_kj B_j by fixed-point iteration to machine precision.
std::array<double, 6> sixFaceAnswer(double rho, double lightRho, double exitance) {
  const double opposite = opposedRectangles(1, 1, 1), adjacent = perpendicularRectangles(1, 1, 1);
  const int oppositeOf[6] = {1, 0, 3, 2, 5, 4};
  std::array<double, 6> b{};
  for (int sweep = 0; sweep < 10000; ++sweep) {
    for (int k = 0; k < 6; ++k) {
      double gathered = 0.0;
      for (int j = 0; j < 6; ++j)
        if (j != k) gathered += (j == oppositeOf[k] ? opposite : adjacent) * b[j];
      b[k] = (k == 1 ? exitance : 0.0) + (k == 1 ? lightRho : rho) * gathered;
    }
  }
  return b;
}

const Imath::C3f kRho(0.3f, 0.5f, 0.8f);
constexpr float kExitance = 10.0f;

std::vector<RadiositySurface> exerciseCube() {
  auto cube = closedBox(1.0f, kRho);
  cube[1].emission = Imath::C3f(kExitance);
  cube[1].reflectivity = Imath::C3f(0.0f);  // the light absorbs what reaches it
  return cube;
}

RadiositySettings exerciseSettings(RadiositySolver solver, FormFactorMethod method) {
  RadiositySettings s;
  s.solver = solver;
  s.method = method;
  s.patchSize = 0.36;  // 4 x 4 cells per triangle, 192 patches
  s.hemicubeResolution = 64;
  s.shootingThreshold = 1e-4;
  s.tolerance = 1e-6;
  return s;
}

// The six-face system built from our own form factors (patch rows summed over faces) gives the
// analytic six-face answer. This is the exercise as stated: one radiosity per face.
void expectSixFaceAnswer(FormFactorMethod method) {
  const PatchedScene scene(exerciseCube(), exerciseSettings(RadiositySolver::kGaussSeidel, method));
  const auto f = scene.surfaceMatrix(6);
  const double opposite = opposedRectangles(1, 1, 1), adjacent = perpendicularRectangles(1, 1, 1);
  const int oppositeOf[6] = {1, 0, 3, 2, 5, 4};
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      if (a != b) {
        EXPECT_NEAR(f[a][b] / (b == oppositeOf[a] ? opposite : adjacent), 1.0, 0.01)
            << toString(method) << " F from face " << a << " to " << b;
      }
  for (int c = 0; c < 3; ++c) {
    std::array<double, 6> b{};
    for (int sweep = 0; sweep < 200; ++sweep)
      for (int k = 0; k < 6; ++k) {
        double gathered = 0.0;
        for (int j = 0; j < 6; ++j) gathered += f[k][j] * b[j];
        b[k] = (k == 1 ? kExitance : 0.0) + (k == 1 ? 0.0 : kRho[c]) * gathered;
      }
    const auto exact = sixFaceAnswer(kRho[c], 0.0, kExitance);
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(b[k] / exact[k], 1.0, 0.01) << toString(method) << " face " << k << " ch " << c;
  }
}

TEST(CubeExercise, SixFaceAnswerWithHemicubes) {
  expectSixFaceAnswer(FormFactorMethod::kHemicube);
}

TEST(CubeExercise, SixFaceAnswerWithRayCasting) {
  expectSixFaceAnswer(FormFactorMethod::kRayCast);
}

// The full patch solution: its direct part, averaged over a face, is rho E F_face->light with
// the analytic F (the area mean of point-to-light form factors is the face-to-light one). The
// total, averaged per face, is not the six-face answer: the walls are brighter near the light and
// the floor sees mostly their dim lower halves, so the constant-per-face model overestimates the
// floor by about 5% (both form-factor methods agree on that). It must still be below it.
void expectPatchSolution(RadiositySolver solver, FormFactorMethod method) {
  const auto cube = exerciseCube();
  const RadiositySettings s = exerciseSettings(solver, method);
  const RadiositySolution solution = solveRadiosity(cube, s);
  ASSERT_TRUE(solution.report.converged) << solution.report.message;
  const PatchMesh mesh = buildPatchMesh(cube, s.patchSize, s.maxPatches);
  std::array<RgbD, 6> direct, total;
  direct.fill(RgbD(0.0));  // Imath colours do not zero themselves
  total.fill(RgbD(0.0));
  std::array<double, 6> area{};
  for (size_t i = 0; i < solution.patchCount(); ++i) {
    const Patch& p = mesh.patches[i];
    direct[p.surface] += toRgbD(solution.patchDirect[i]) * p.area;
    total[p.surface] += toRgbD(solution.patchRadiosity[i]) * p.area;
    area[p.surface] += p.area;
  }
  const double opposite = opposedRectangles(1, 1, 1), adjacent = perpendicularRectangles(1, 1, 1);
  for (int c = 0; c < 3; ++c) {
    const auto sixFace = sixFaceAnswer(kRho[c], 0.0, kExitance);
    for (int face : {0, 2, 3, 4, 5}) {
      const double exactDirect = kRho[c] * kExitance * (face == 0 ? opposite : adjacent);
      EXPECT_NEAR(direct[face][c] / area[face] / exactDirect, 1.0, 0.01)
          << toString(solver) << "/" << toString(method) << " face " << face << " ch " << c;
      EXPECT_LT(total[face][c] / area[face], sixFace[face] * 1.01);
      EXPECT_GT(total[face][c] / area[face], sixFace[face] * 0.9);
    }
    EXPECT_NEAR(total[1][c] / area[1], kExitance, 1e-5);
  }
}

TEST(CubeExercise, PatchSolutionGaussSeidelHemicubes) {
  expectPatchSolution(RadiositySolver::kGaussSeidel, FormFactorMethod::kHemicube);
}

TEST(CubeExercise, PatchSolutionProgressiveHemicubes) {
  expectPatchSolution(RadiositySolver::kProgressive, FormFactorMethod::kHemicube);
}

TEST(CubeExercise, PatchSolutionProgressiveRayCasting) {
  expectPatchSolution(RadiositySolver::kProgressive, FormFactorMethod::kRayCast);
}

}  // namespace
}  // namespace tessera::radiosity::testing
