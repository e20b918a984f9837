// Point and spot lights: they deliver I cos(theta) / r^2 to the patches they see, which is direct
// light (kept in B_direct), and everything reflected after that is radiosity's indirect light.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "renderer/radiosity/solution_key.h"
#include "test_scenes.h"

namespace tessera::radiosity::testing {
namespace {

RadiositySettings lightSettings(RadiositySolver solver) {
  RadiositySettings s;
  s.solver = solver;
  s.patchSize = 0.25;
  s.hemicubeResolution = 32;
  s.shootingThreshold = 1e-5;
  s.tolerance = 1e-7;
  return s;
}

TEST(PointLight, LightsAFloorWithInverseSquareAndCosine) {
  const std::vector<RadiositySurface> floor = {
      quad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, Imath::C3f(0.5f, 0.25f, 0.1f))};
  RadiosityPointLight light;
  light.position = Imath::V3f(0.3f, 0.7f, -0.2f);
  light.intensity = Imath::C3f(2.0f);
  const RadiositySettings s = lightSettings(RadiositySolver::kProgressive);
  const RadiositySolution solution = solveRadiosity(floor, {light}, s);
  const PatchMesh mesh = buildPatchMesh(floor, s.patchSize, s.maxPatches);
  for (size_t i = 0; i < mesh.patches.size(); ++i) {
    const Imath::V3f d = light.position - mesh.patches[i].centre;
    const double expected = 2.0 * (d.y / d.length()) / d.length2();
    EXPECT_NEAR(solution.patchRadiosity[i].x, 0.5 * expected, 1e-5 * expected) << i;
    EXPECT_NEAR(solution.patchRadiosity[i].z, 0.1 * expected, 1e-5 * expected) << i;
    // Nothing else to bounce from: all of it is direct.
    EXPECT_EQ(solution.patchDirect[i], solution.patchRadiosity[i]);
  }
}

TEST(PointLight, IsShadowedByOccluders) {
  std::vector<RadiositySurface> scene = {
      quad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, Imath::C3f(0.5f)),
      // A black card halfway up over the whole floor, facing down.
      quad({-2, 0.5f, -2}, {4, 0, 0}, {0, 0, 4}, Imath::C3f(0.0f))};
  RadiosityPointLight light;
  light.position = Imath::V3f(0.0f, 1.0f, 0.0f);
  light.intensity = Imath::C3f(1.0f);
  const RadiositySolution solution =
      solveRadiosity(scene, {light}, lightSettings(RadiositySolver::kProgressive));
  for (size_t i = 0; i < solution.patchCount(); ++i)
    EXPECT_EQ(solution.patchRadiosity[i], Imath::C3f(0.0f));
}

// A point light in the middle of a closed box: its whole power 4 pi I lands on the walls, and the
// box then reflects it like a furnace, so the area-mean B is rho 4 pi I / (A (1 - rho)) with
// rho 4 pi I / A of it direct.
TEST(PointLight, ClosedBoxConservesItsPower) {
  const float rho = 0.6f;
  const auto box = closedBox(1.0f, Imath::C3f(rho));
  RadiosityPointLight light;
  light.position = Imath::V3f(0.5f, 0.5f, 0.5f);
  light.intensity = Imath::C3f(1.0f);
  const double pi = std::numbers::pi;
  for (RadiositySolver solver : {RadiositySolver::kGaussSeidel, RadiositySolver::kProgressive}) {
    RadiositySettings s = lightSettings(solver);
    s.patchSize = 0.2;  // patch centres sample the irradiance: fine patches integrate it well
    const RadiositySolution solution = solveRadiosity(box, {light}, s);
    ASSERT_TRUE(solution.report.converged) << solution.report.message;
    const PatchMesh mesh = buildPatchMesh(box, s.patchSize, s.maxPatches);
    double total = 0.0, direct = 0.0, area = 0.0;
    for (size_t i = 0; i < mesh.patches.size(); ++i) {
      total += solution.patchRadiosity[i].x * mesh.patches[i].area;
      direct += solution.patchDirect[i].x * mesh.patches[i].area;
      area += mesh.patches[i].area;
    }
    EXPECT_NEAR(direct / (rho * 4.0 * pi), 1.0, 0.01) << toString(solver);
    EXPECT_NEAR(total / (rho * 4.0 * pi / (1.0 - rho)), 1.0, 0.01) << toString(solver);
  }
}

TEST(PointLight, SpotConeCutsOff) {
  const std::vector<RadiositySurface> floor = {
      quad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, Imath::C3f(0.5f))};
  RadiosityPointLight spot;
  spot.position = Imath::V3f(0.0f, 1.0f, 0.0f);
  spot.intensity = Imath::C3f(1.0f);
  spot.direction = Imath::V3f(0.0f, -1.0f, 0.0f);
  spot.cosCone = std::cos(0.2f);
  spot.cosEdge = std::cos(0.3f);
  const RadiosityPointLight point = [&] {
    RadiosityPointLight p = spot;
    p.cosCone = p.cosEdge = -1.0f;
    return p;
  }();
  const RadiositySettings s = lightSettings(RadiositySolver::kProgressive);
  const RadiositySolution lit = solveRadiosity(floor, {spot}, s);
  const RadiositySolution full = solveRadiosity(floor, {point}, s);
  const PatchMesh mesh = buildPatchMesh(floor, s.patchSize, s.maxPatches);
  int inside = 0, outside = 0;
  for (size_t i = 0; i < mesh.patches.size(); ++i) {
    const Imath::V3f d = (mesh.patches[i].centre - spot.position).normalized();
    const float c = d.dot(spot.direction);
    if (c >= spot.cosCone) {
      EXPECT_EQ(lit.patchRadiosity[i], full.patchRadiosity[i]);
      ++inside;
    } else if (c <= spot.cosEdge) {
      EXPECT_EQ(lit.patchRadiosity[i].x, 0.0f);
      ++outside;
    } else {
      EXPECT_LT(lit.patchRadiosity[i].x, full.patchRadiosity[i].x);
    }
  }
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 0);
}

TEST(PointLight, TakesPartInTheKeyAndIsValidated) {
  const auto room = cornellLikeRoom();
  const RadiositySettings s = lightSettings(RadiositySolver::kProgressive);
  RadiosityPointLight light;
  light.intensity = Imath::C3f(1.0f);
  EXPECT_EQ(solutionKey(room, s), solutionKey(room, s, {}));
  EXPECT_NE(solutionKey(room, s), solutionKey(room, s, {light}));
  RadiosityPointLight moved = light;
  moved.position.x += 0.1f;
  EXPECT_NE(solutionKey(room, s, {light}), solutionKey(room, s, {moved}));
  light.intensity.y = -1.0f;
  EXPECT_THROW(solveRadiosity(room, {light}, s), RadiosityError);
}

}  // namespace
}  // namespace tessera::radiosity::testing
