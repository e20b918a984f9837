// The furnace: a closed box where every patch has the same reflectivity rho and emission E
// solves to B = E / (1 - rho) everywhere, for both solvers. rho = 0.999 converges or stops at its
// cap with a report that says why, and never yields NaN.
#include <gtest/gtest.h>

#include <cmath>

#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "test_scenes.h"

namespace tessera::radiosity::testing {
namespace {

std::vector<RadiositySurface> furnace(float rho, float emission) {
  auto box = closedBox(1.0f, Imath::C3f(rho));
  for (auto& face : box) face.emission = Imath::C3f(emission, 2.0f * emission, 0.5f * emission);
  return box;
}

RadiositySettings furnaceSettings(RadiositySolver solver) {
  RadiositySettings s;
  s.solver = solver;
  s.patchSize = 0.6;          // 3 divisions per triangle, 108 patches
  s.hemicubeResolution = 64;  // 4 x 4 origins of 16 pixels
  s.shootingThreshold = 1e-5;
  s.maxShots = 400000;
  s.tolerance = 1e-7;
  s.maxIterations = 20000;
  return s;
}

// Every patch within `patchTolerance`, and the area-weighted mean (all patches of the box have
// the same area) within `meanTolerance`.
void expectFurnace(RadiositySolver solver, float rho, double patchTolerance, double meanTolerance) {
  const float e = 3.0f;
  const RadiositySolution solution = solveRadiosity(furnace(rho, e), furnaceSettings(solver));
  ASSERT_TRUE(solution.report.converged) << solution.report.message;
  const double exact[3] = {e / (1.0 - rho), 2.0 * e / (1.0 - rho), 0.5 * e / (1.0 - rho)};
  for (int c = 0; c < 3; ++c) {
    double mean = 0.0;
    for (size_t i = 0; i < solution.patchCount(); ++i) {
      ASSERT_NEAR(solution.patchRadiosity[i][c] / exact[c], 1.0, patchTolerance)
          << toString(solver) << " rho " << rho << " patch " << i << " channel " << c;
      mean += solution.patchRadiosity[i][c] / solution.patchCount();
    }
    EXPECT_NEAR(mean / exact[c], 1.0, meanTolerance) << toString(solver) << " rho " << rho;
  }
}

// Gathering with the hemicube uses each patch's own row, which sums to 1: exact.
TEST(Furnace, GaussSeidelSolvesToEOverOneMinusRho) {
  for (float rho : {0.1f, 0.5f, 0.9f, 0.99f})
    expectFurnace(RadiositySolver::kGaussSeidel, rho, 1e-4, 1e-4);
}

// Shooting conserves energy exactly (rows sum to 1), so the mean is exact up to the unshot power
// left at the threshold (1e-5 of emitted, still to be reflected rho / (1 - rho) times). What a
// single patch receives depends on its neighbours' hemicubes (their columns, not its row), and
// patch-level reciprocity of point-sampled hemicubes holds to about 2%: that is the per-patch
// bound.
TEST(Furnace, ProgressiveSolvesToEOverOneMinusRho) {
  for (float rho : {0.1f, 0.5f, 0.9f, 0.99f})
    expectFurnace(RadiositySolver::kProgressive, rho, 0.03,
                  1e-5 * (1.0 + rho / (1.0 - rho)) + 1e-5);
}

// The whole solve, not only the form factors, is independent of the scene's scale.
TEST(Furnace, HoldsAtTinyAndHugeScales) {
  for (float scale : {1e-3f, 1e5f}) {
    auto box = closedBox(scale, Imath::C3f(0.7f));
    for (auto& face : box) face.emission = Imath::C3f(1.0f);
    for (RadiositySolver solver : {RadiositySolver::kGaussSeidel, RadiositySolver::kProgressive}) {
      RadiositySettings s = furnaceSettings(solver);
      s.patchSize = 0.6 * scale;
      const RadiositySolution solution = solveRadiosity(box, s);
      ASSERT_TRUE(solution.report.converged) << solution.report.message;
      double mean = 0.0;
      for (const auto& b : solution.patchRadiosity) mean += b.x / solution.patchCount();
      EXPECT_NEAR(mean * 0.3, 1.0, 1e-3) << toString(solver) << " at scale " << scale;
    }
  }
}

// The ambient term makes an early, unconverged progressive solution right on average: the
// area-weighted mean of B + rho * ambient is E / (1 - rho) after any number of shots.
TEST(Furnace, AmbientTermCompletesAnEarlySolution) {
  RadiositySettings s = furnaceSettings(RadiositySolver::kProgressive);
  s.shootingThreshold = 0.9;
  const float rho = 0.8f;
  const RadiositySolution early = solveRadiosity(furnace(rho, 1.0f), s);
  ASSERT_GT(early.report.shots, 0);
  ASSERT_LT(early.report.shots, 108);
  double weighted = 0.0, plain = 0.0, area = 0.0;
  // All patches of the box have the same area.
  for (size_t i = 0; i < early.patchCount(); ++i) {
    weighted += early.patchRadiosity[i].x + rho * early.ambient.x;
    plain += early.patchRadiosity[i].x;
    area += 1.0;
  }
  EXPECT_NEAR(weighted / area, 1.0 / (1.0 - rho), 1e-4);
  EXPECT_LT(plain / area, 0.9 / (1.0 - rho));  // without it the image is too dark
}

void expectFiniteAndReported(const RadiositySolution& solution) {
  for (size_t i = 0; i < solution.patchCount(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(solution.patchRadiosity[i][c]));
  for (const auto& v : solution.vertexRadiosity)
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(v[c]));
  if (!solution.report.converged) {
    EXPECT_NE(solution.report.message.find("reflectivity near 1"), std::string::npos)
        << solution.report.message;
    EXPECT_NE(solution.report.message.find("stopped before converging"), std::string::npos);
  }
}

TEST(Furnace, NearlyPerfectReflectorStopsWithAReport) {
  const float rho = 0.999f;
  for (RadiositySolver solver : {RadiositySolver::kGaussSeidel, RadiositySolver::kProgressive}) {
    RadiositySettings s = furnaceSettings(solver);
    s.maxShots = 20000;
    s.maxIterations = 500;
    const RadiositySolution solution = solveRadiosity(furnace(rho, 1.0f), s);
    EXPECT_FALSE(solution.report.converged) << toString(solver);
    expectFiniteAndReported(solution);
    // What it has is a lower bound that is already far along.
    EXPECT_LT(solution.patchRadiosity[0].x, 1.0 / (1.0 - rho));
    EXPECT_GT(solution.patchRadiosity[0].x, 10.0);
  }
}

TEST(Furnace, NearlyPerfectReflectorConvergesWithEnoughIterations) {
  const float rho = 0.999f;
  RadiositySettings s = furnaceSettings(RadiositySolver::kGaussSeidel);
  s.tolerance = 1e-6;
  s.maxIterations = 100000;
  const RadiositySolution solution = solveRadiosity(furnace(rho, 1.0f), s);
  expectFiniteAndReported(solution);
  ASSERT_TRUE(solution.report.converged) << solution.report.message;
  EXPECT_NEAR(solution.patchRadiosity[0].x * (1.0 - rho), 1.0, 2e-3);
}

TEST(Furnace, ReflectivityOfOneIsRefused) {
  auto box = furnace(0.5f, 1.0f);
  box[3].reflectivity = Imath::C3f(0.5f, 1.0f, 0.5f);
  try {
    solveRadiosity(box, furnaceSettings(RadiositySolver::kGaussSeidel));
    FAIL() << "expected an error";
  } catch (const RadiosityError& e) {
    EXPECT_NE(std::string(e.what()).find("surface 3 'x1': reflectivity.g = 1"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tessera::radiosity::testing
