// Shooter groups (substructuring): a partition of the patches into triangles of g x g grid
// cells, emitters alone; a grouped progressive solve conserves power shot by shot and, in a
// closed box, reaches the furnace's mean; settings that cannot be grouped are refused by name.
#include "renderer/radiosity/shooter_groups.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>

#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/progressive_solver.h"
#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "renderer/radiosity/shooting_round.h"
#include "renderer/radiosity/solution_key.h"
#include "test_scenes.h"

namespace tessera::radiosity::testing {
namespace {

RadiositySettings groupedSettings(int group) {
  RadiositySettings s;
  s.patchSize = 0.12;  // 16 divisions per unit triangle: 256 patches per triangle side
  s.hemicubeResolution = 32;
  s.hemicubeOrigins = 1;
  s.shooterGroup = group;
  return s;
}

TEST(ShooterGroups, PartitionThePatchesIntoTrianglesOfGridCells) {
  const auto room = cornellLikeRoom();
  for (int g : {1, 2, 4, 16}) {
    const PatchMesh mesh = buildPatchMesh(room, 0.12, 1 << 20, g);
    const ShooterGroups& groups = mesh.shooters;
    ASSERT_EQ(groups.groupOf.size(), mesh.patches.size());
    std::vector<int> seen(mesh.patches.size(), 0);
    for (size_t k = 0; k < groups.size(); ++k) {
      const ShooterGroup& group = groups.groups[k];
      ASSERT_GT(group.memberCount, 0u);
      const Patch& first = mesh.patches[*groups.begin(k)];
      double area = 0.0;
      for (const uint32_t* m = groups.begin(k); m != groups.end(k); ++m) {
        ++seen[*m];
        EXPECT_EQ(groups.groupOf[*m], static_cast<int>(k));
        const Patch& p = mesh.patches[*m];
        // One side of one triangle, one plane.
        EXPECT_EQ(std::tie(p.surface, p.sourceTriangle, p.back),
                  std::tie(first.surface, first.sourceTriangle, first.back));
        EXPECT_EQ(p.normal, group.normal);
        area += p.area;
      }
      EXPECT_NEAR(group.area, area, 1e-12 * area);
      const TriangleLayout& layout = mesh.layout[first.surface][first.sourceTriangle];
      const int f = std::min(g, layout.divisions);
      const bool emits = first.emission != Imath::C3f(0.0f);
      // A cell of the coarse grid holds f^2 cells of the fine one; emitters shoot alone.
      EXPECT_EQ(group.memberCount, emits ? 1u : static_cast<uint32_t>(f * f)) << "group " << k;
    }
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }))
        << "every patch in exactly one group";
    if (g == 1) {
      for (size_t p = 0; p < mesh.patches.size(); ++p)
        ASSERT_EQ(groups.groupOf[p], static_cast<int>(p)) << "ungrouped: group id = patch id";
    }
  }
}

// The group's centre is the centroid of its cell of the coarse grid (an up or down triangle
// made of similar fine ones): its members' area-weighted mean.
TEST(ShooterGroups, AGroupIsACellOfTheCoarseGrid) {
  const PatchMesh fine = buildPatchMesh({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0})}, 0.2, 1 << 20, 2);
  const PatchMesh coarse = buildPatchMesh({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0})}, 0.4, 1 << 20);
  ASSERT_EQ(fine.layout[0][0].divisions, 2 * coarse.layout[0][0].divisions);
  ASSERT_EQ(fine.shooters.size(), coarse.patches.size());
  std::set<std::tuple<float, float, float>> centres;
  for (const Patch& p : coarse.patches) centres.insert({p.centre.x, p.centre.y, p.centre.z});
  for (const ShooterGroup& group : fine.shooters.groups) {
    double nearest = 1e9;
    for (const Patch& p : coarse.patches)
      nearest = std::min<double>(nearest, (p.centre - group.centre).length());
    EXPECT_LT(nearest, 1e-6);
  }
}

// Every grouped shot: what leaves = what lands + what escapes, and in a closed box nothing
// escapes; over the solve, emitted = absorbed + escaped + still unshot.
TEST(ShooterGroups, AGroupedSolveConservesPower) {
  for (bool closed : {true, false}) {
    auto surfaces = closed ? closedBox(1.0f, Imath::C3f(0.6f, 0.5f, 0.4f)) : cornellLikeRoom();
    if (closed) surfaces[1].emission = Imath::C3f(2.0f, 1.0f, 3.0f);  // the ceiling emits
    const RadiositySettings s = groupedSettings(4);
    PatchedScene scene(surfaces, s);
    ASSERT_LT(scene.mesh.shooters.size(), scene.mesh.patches.size() / 4);
    const FormFactorRows rows(*scene.calculator, scene.mesh.shooters.size(),
                              scene.mesh.patches.size(), s.rowCacheBytes);
    RadiosityState state = RadiosityState::initial(scene.mesh);
    const double emitted = emittedPower(scene.mesh);
    double escaped = 0.0, absorbed = 0.0;
    for (int round = 0; round < 30; ++round) {
      const auto shooters = chooseShooters(scene.mesh, state, 5);
      ASSERT_FALSE(shooters.empty());
      const RoundDelta delta = shootRound(scene.mesh, rows, state, shooters);
      for (size_t k = 0; k < shooters.size(); ++k) {
        const ShotEnergy& e = delta.energy[k];
        // What leaves is the members' unshot power.
        double members = 0.0;
        for (const uint32_t* m = scene.mesh.shooters.begin(shooters[k]);
             m != scene.mesh.shooters.end(shooters[k]); ++m)
          members += channelSum(state.unshot[*m]) * scene.mesh.patches[*m].area;
        EXPECT_NEAR(channelSum(e.leaving), members, 1e-12 * members);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(e.leaving[c], e.incident[c] + e.escaped[c], 1e-9 * (1.0 + e.leaving[c]));
          if (closed) {
            EXPECT_LT(e.escaped[c], 1e-6 * e.leaving[c] + 1e-12);
          }
          escaped += e.escaped[c];
          absorbed += e.incident[c] - e.reflected[c];
        }
      }
      // What the receivers got is the reflected power, to the fixed point's exactness.
      double reflected = 0.0, received = 0.0;
      for (const ShotEnergy& e : delta.energy) reflected += channelSum(e.reflected);
      for (size_t j = 0; j < delta.received.size(); ++j)
        received += channelSum(delta.received[j]) * scene.mesh.patches[j].area;
      EXPECT_NEAR(received, reflected, 1e-9 * reflected);
      applyRound(scene.mesh, state, delta);
      for (int shooter : shooters)
        for (const uint32_t* m = scene.mesh.shooters.begin(shooter);
             m != scene.mesh.shooters.end(shooter); ++m)
          EXPECT_EQ(state.unshotEmission[*m], RgbD(0.0));
    }
    EXPECT_NEAR(emitted, absorbed + escaped + unshotPower(scene.mesh, state), 1e-9 * emitted);
  }
}

// A closed box of one reflectivity, lit by its ceiling: all the power is absorbed in the end, so
// the area-weighted mean of B is the mean emission over (1 - rho), as in the furnace, grouped or
// not; and grouping shoots fewer times to get there.
TEST(ShooterGroups, AClosedBoxReachesTheFurnaceMean) {
  const float rho = 0.7f;
  auto box = closedBox(1.0f, Imath::C3f(rho));
  box[1].emission = Imath::C3f(6.0f);
  int64_t ungroupedShots = 0;
  for (int g : {1, 4}) {
    RadiositySettings s = groupedSettings(g);
    s.shootingThreshold = 1e-4;
    const RadiositySolution solution = solveRadiosity(box, s);
    ASSERT_TRUE(solution.report.converged) << solution.report.message;
    const PatchMesh mesh = buildPatchMesh(box, s.patchSize, s.maxPatches, g);
    double weighted = 0.0, area = 0.0, emitted = 0.0;
    for (size_t i = 0; i < mesh.patches.size(); ++i) {
      weighted += solution.patchRadiosity[i].x * mesh.patches[i].area;
      emitted += mesh.patches[i].emission.x * mesh.patches[i].area;
      area += mesh.patches[i].area;
    }
    const double exact = emitted / area / (1.0 - rho);
    // The unshot 1e-4 is still to be reflected rho / (1 - rho) times.
    EXPECT_NEAR(weighted / area / exact, 1.0, 1e-4 * (1.0 + rho / (1.0 - rho))) << "group " << g;
    if (g == 1) ungroupedShots = solution.report.shots;
    if (g > 1) {
      EXPECT_LT(solution.report.shots * 4, ungroupedShots);
    }
  }
}

void expectRefused(const RadiositySettings& s, const std::string& words) {
  try {
    validate(s);
    ADD_FAILURE() << "expected an error containing '" << words << "'";
  } catch (const RadiosityError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(ShooterGroups, SettingsThatCannotBeGroupedAreRefusedByName) {
  RadiositySettings s;
  for (int bad : {0, 3, 6, 32, -2}) {
    s.shooterGroup = bad;
    expectRefused(s, "shooter_group = " + std::to_string(bad) + ".000000, expected a power of two");
  }
  s.shooterGroup = 2;
  s.solver = RadiositySolver::kGaussSeidel;
  expectRefused(s, "shooter_group = 2 needs the progressive solver");
  s.solver = RadiositySolver::kProgressive;
  s.method = FormFactorMethod::kRayCast;
  expectRefused(s, "shooter_group = 2 needs hemicube form factors");
}

TEST(ShooterGroups, TheGroupIsPartOfTheSolutionKey) {
  const auto room = cornellLikeRoom();
  RadiositySettings a = groupedSettings(1), b = groupedSettings(2);
  EXPECT_NE(solutionKey(room, a, {}), solutionKey(room, b, {}));
}

}  // namespace
}  // namespace tessera::radiosity::testing
