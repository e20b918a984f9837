// Shooting rounds as pure functions: energy is conserved in every shot, splitting the work over
// several shooters per round gives the same solution within the stated tolerance and the same
// bytes for the same split, and progressive refinement agrees with Gauss-Seidel.
#include "renderer/radiosity/shooting_round.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>

#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/progressive_solver.h"
#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "renderer/radiosity/round_partial.h"
#include "renderer/radiosity/solution_serialization.h"
#include "test_scenes.h"

namespace tessera::radiosity::testing {
namespace {

RadiositySettings roomSettings() {
  RadiositySettings s;
  s.patchSize = 0.2;
  s.hemicubeResolution = 64;
  s.shootingThreshold = 1e-4;
  s.tolerance = 1e-7;
  return s;
}

// What leaves a shooter equals what its receivers intercept plus what escapes, and the receivers
// keep rho of what they intercept.
void expectShotsConserveEnergy(const std::vector<RadiositySurface>& surfaces, bool closed,
                               FormFactorMethod method) {
  RadiositySettings s = roomSettings();
  s.method = method;
  PatchedScene scene(surfaces, s);
  const FormFactorRows rows(*scene.calculator, scene.mesh.shooters.size(),
                            scene.mesh.patches.size(), s.rowCacheBytes);
  RadiosityState state = RadiosityState::initial(scene.mesh);
  double emitted = emittedPower(scene.mesh), escapedTotal = 0.0, absorbedTotal = 0.0;
  for (int round = 0; round < 40; ++round) {
    const auto shooters = chooseShooters(scene.mesh, state, 3);
    ASSERT_FALSE(shooters.empty());
    const RoundDelta delta = shootRound(scene.mesh, rows, state, shooters);
    for (const ShotEnergy& e : delta.energy) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(e.leaving[c], e.incident[c] + e.escaped[c], 1e-9 * (1.0 + e.leaving[c]));
        EXPECT_LE(e.reflected[c], e.incident[c] * (1.0 + 1e-6));
        if (closed && method == FormFactorMethod::kHemicube) {
          EXPECT_LT(e.escaped[c], 1e-6 * e.leaving[c] + 1e-12);
        }
        escapedTotal += e.escaped[c];
        absorbedTotal += e.incident[c] - e.reflected[c];
      }
    }
    applyRound(scene.mesh, state, delta);
  }
  // Over the whole run: emitted = absorbed + escaped + still unshot.
  EXPECT_NEAR(emitted, absorbedTotal + escapedTotal + unshotPower(scene.mesh, state),
              1e-6 * emitted);
}

TEST(ShootingRound, ConservesEnergyInAnOpenRoom) {
  expectShotsConserveEnergy(cornellLikeRoom(), false, FormFactorMethod::kHemicube);
}

TEST(ShootingRound, ConservesEnergyInAClosedBox) {
  auto box = closedBox(1.0f, Imath::C3f(0.6f, 0.4f, 0.2f));
  box[1].emission = Imath::C3f(5.0f);
  expectShotsConserveEnergy(box, true, FormFactorMethod::kHemicube);
  expectShotsConserveEnergy(box, true, FormFactorMethod::kRayCast);
}

TEST(ShootingRound, IsAPureFunctionOfStateAndShooters) {
  const RadiositySettings s = roomSettings();
  PatchedScene scene(cornellLikeRoom(), s);
  const FormFactorRows rows(*scene.calculator, scene.mesh.shooters.size(),
                            scene.mesh.patches.size(), 0);  // no cache
  RadiosityState state = RadiosityState::initial(scene.mesh);
  applyRound(scene.mesh, state,
             shootRound(scene.mesh, rows, state, chooseShooters(scene.mesh, state, 4)));
  const RadiosityState before = state;
  const auto shooters = chooseShooters(scene.mesh, state, 5);
  const RoundDelta a = shootRound(scene.mesh, rows, state, shooters);
  const RoundDelta b = shootRound(scene.mesh, rows, state, shooters);
  ASSERT_EQ(a.received.size(), b.received.size());
  EXPECT_EQ(0, std::memcmp(a.received.data(), b.received.data(), a.received.size() * sizeof(RgbD)));
  EXPECT_EQ(0, std::memcmp(state.radiosity.data(), before.radiosity.data(),
                           state.radiosity.size() * sizeof(RgbD)));
  // A round of several shooters is the exact (fixed-point) sum of its parts.
  const RoundInput input = makeRoundInput(scene.mesh, 0, 0, state, shooters);
  std::vector<RoundPartial> parts;
  for (uint32_t k = 0; k < 4; ++k) parts.push_back(shootPartial(scene.mesh, rows, input, k, 4));
  const RoundDelta summed = mergePartials(input, parts, scene.mesh.patches.size());
  EXPECT_EQ(
      0, std::memcmp(summed.received.data(), a.received.data(), a.received.size() * sizeof(RgbD)));
}

TEST(ShootingRound, RefusesBadShooters) {
  PatchedScene scene(cornellLikeRoom(), roomSettings());
  const FormFactorRows rows(*scene.calculator, scene.mesh.shooters.size(),
                            scene.mesh.patches.size(), 0);
  const RadiosityState state = RadiosityState::initial(scene.mesh);
  EXPECT_THROW(shootRound(scene.mesh, rows, state, {0, 0}), RadiosityError);
  EXPECT_THROW(shootRound(scene.mesh, rows, state, {-1}), RadiosityError);
  EXPECT_THROW(shootRound(scene.mesh, rows, state, {static_cast<int>(scene.mesh.patches.size())}),
               RadiosityError);
}

double maxRelativeDifference(const RadiositySolution& a, const RadiositySolution& b) {
  double maxB = 0.0, worst = 0.0;
  for (const auto& v : a.patchRadiosity)
    maxB = std::max({maxB, double(v.x), double(v.y), double(v.z)});
  for (size_t i = 0; i < a.patchCount(); ++i)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(double(a.patchRadiosity[i][c]) - b.patchRadiosity[i][c]));
  return worst / maxB;
}

TEST(ShootingRound, SplittingRoundsGivesTheSameSolution) {
  RadiositySettings s = roomSettings();
  s.patchSize = 0.5;
  s.shootingThreshold = 1e-5;
  std::vector<RadiositySolution> solutions;
  for (int perRound : {1, 4, 16}) {
    s.shootersPerRound = perRound;
    solutions.push_back(solveRadiosity(cornellLikeRoom(), s));
    ASSERT_TRUE(solutions.back().report.converged);
  }
  // Each stops with at most 1e-5 of the emitted power unshot; the light is ~3% of the surface and
  // B is relative to the brightest patch (the light), so 1e-4 bounds the difference.
  EXPECT_LT(maxRelativeDifference(solutions[0], solutions[1]), 1e-4);
  EXPECT_LT(maxRelativeDifference(solutions[0], solutions[2]), 1e-4);
  EXPECT_NE(solutions[0].report.rounds, solutions[2].report.rounds);
}

// Unset, the round size follows the mesh: about 1 in 32 patches, within [16, 1024]; a value
// the scene sets is kept.
TEST(ShootingRound, RoundSizeFollowsThePatchCountUnlessSet) {
  RadiositySettings s;
  EXPECT_EQ(s.shootersPerRound, 0);
  EXPECT_EQ(shootersPerRound(s, 10), 16);
  EXPECT_EQ(shootersPerRound(s, 1016), 31);
  EXPECT_EQ(shootersPerRound(s, 4064), 127);
  EXPECT_EQ(shootersPerRound(s, 16256), 508);
  EXPECT_EQ(shootersPerRound(s, 10'000'000), 1024);
  s.shootersPerRound = 3;
  EXPECT_EQ(shootersPerRound(s, 4064), 3);
  s.shootersPerRound = -1;
  EXPECT_THROW(validate(s), RadiosityError);

  // A solve at the automatic size shoots rounds of that many patches and meets its threshold.
  RadiositySettings automatic = roomSettings();
  automatic.patchSize = 0.1;
  automatic.shootersPerRound = 0;
  const RadiositySolution solution = solveRadiosity(cornellLikeRoom(), automatic);
  ASSERT_TRUE(solution.report.converged);
  const int perRound = shootersPerRound(automatic, solution.patchCount());
  ASSERT_GT(perRound, 16) << solution.patchCount() << " patches";
  // No round shoots more than that, and rounds are larger than the 16 a fixed size gave.
  EXPECT_GE(solution.report.rounds * perRound, solution.report.shots);
  EXPECT_LT(solution.report.rounds, solution.report.shots / 16);
  EXPECT_LE(solution.report.unshotFraction, automatic.shootingThreshold);
}

TEST(ShootingRound, SameSplitGivesTheSameBytes) {
  RadiositySettings s = roomSettings();
  s.patchSize = 0.5;
  s.shootersPerRound = 4;
  const RadiositySolution first = solveRadiosity(cornellLikeRoom(), s);
  EXPECT_EQ(serializeSolution(first), serializeSolution(solveRadiosity(cornellLikeRoom(), s)));
  // Recomputing every row instead of caching must not change a value either (only the report's
  // cost counters differ).
  s.rowCacheBytes = 0;
  const RadiositySolution uncached = solveRadiosity(cornellLikeRoom(), s);
  ASSERT_EQ(first.patchCount(), uncached.patchCount());
  EXPECT_EQ(0, std::memcmp(first.patchRadiosity.data(), uncached.patchRadiosity.data(),
                           first.patchCount() * sizeof(Imath::C3f)));
  EXPECT_GT(uncached.report.rowsComputed, first.report.rowsComputed);
}

TEST(ShootingRound, ThreadCountDoesNotChangeABit) {
  for (FormFactorMethod method : {FormFactorMethod::kHemicube, FormFactorMethod::kRayCast}) {
    RadiositySettings s = roomSettings();
    s.patchSize = 0.4;
    s.method = method;
    s.shootersPerRound = 3;
    s.shootingThreshold = 1e-2;
    const auto parallel = serializeSolution(solveRadiosity(cornellLikeRoom(), s));
    std::vector<uint8_t> serial;
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      serial = serializeSolution(solveRadiosity(cornellLikeRoom(), s));
    }
    EXPECT_EQ(parallel, serial) << toString(method);
  }
}

// Rounds of many shots over fine rows are split into chunks over the threads, each summing into
// its own fixed-point accumulator (small rounds stay on one thread): the sums must not depend on
// the split either.
TEST(ShootingRound, ThreadCountDoesNotChangeABitOfALargeRound) {
  RadiositySettings s = roomSettings();
  s.patchSize = 0.1;
  s.hemicubeResolution = 32;
  s.hemicubeOrigins = 1;
  s.shootersPerRound = 400;
  s.shootingThreshold = 0.3;
  const auto parallel = solveRadiosity(cornellLikeRoom(), s);
  ASSERT_GT(parallel.patchCount(), 1000u);
  std::vector<uint8_t> serial;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    serial = serializeSolution(solveRadiosity(cornellLikeRoom(), s));
  }
  EXPECT_EQ(serializeSolution(parallel), serial);
}

TEST(SolverAgreement, GaussSeidelAndProgressiveAgree) {
  for (FormFactorMethod method : {FormFactorMethod::kHemicube, FormFactorMethod::kRayCast}) {
    RadiositySettings s = roomSettings();
    s.method = method;
    s.patchSize = 0.4;
    s.shootingThreshold = 1e-6;
    s.solver = RadiositySolver::kGaussSeidel;
    const RadiositySolution gs = solveRadiosity(cornellLikeRoom(), s);
    s.solver = RadiositySolver::kProgressive;
    const RadiositySolution pr = solveRadiosity(cornellLikeRoom(), s);
    ASSERT_TRUE(gs.report.converged && pr.report.converged);
    // Gathering uses each patch's row, shooting its column; they agree to the patch-level
    // reciprocity of the form factors (about 2%), and the power-weighted totals agree closely.
    EXPECT_LT(maxRelativeDifference(gs, pr), 0.02) << toString(method);
    const PatchMesh mesh = buildPatchMesh(cornellLikeRoom(), s.patchSize, s.maxPatches);
    double powerGs = 0.0, powerPr = 0.0;
    for (size_t i = 0; i < mesh.patches.size(); ++i) {
      powerGs += mesh.patches[i].area * gs.patchRadiosity[i].x;
      powerPr += mesh.patches[i].area * pr.patchRadiosity[i].x;
    }
    EXPECT_NEAR(powerPr / powerGs, 1.0, 0.01) << toString(method);
  }
}

}  // namespace
}  // namespace tessera::radiosity::testing
