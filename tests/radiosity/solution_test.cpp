// The solution as the farm and the integrators see it: a key that changes with every input that
// matters, bytes that round-trip exactly and are checked on the way in, a cache, and Gouraud
// lookups with the direct part kept apart (B_indirect = B - E - B_direct).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/radiosity_lookup.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "renderer/radiosity/solution_key.h"
#include "renderer/radiosity/solution_serialization.h"
#include "test_scenes.h"

namespace tessera::radiosity::testing {
namespace {

RadiositySettings quick() {
  RadiositySettings s;
  s.patchSize = 0.34;
  s.hemicubeResolution = 32;
  s.shootingThreshold = 1e-3;
  return s;
}

TEST(SolutionKey, ChangesWithEveryInputThatMatters) {
  const auto room = cornellLikeRoom();
  const RadiositySettings s = quick();
  const uint64_t key = solutionKey(room, s);
  EXPECT_EQ(key, solutionKey(cornellLikeRoom(), s));
  auto changed = room;
  changed[3].reflectivity.y += 0.01f;
  EXPECT_NE(key, solutionKey(changed, s));
  changed = room;
  changed[5].emission.x *= 2.0f;
  EXPECT_NE(key, solutionKey(changed, s));
  changed = room;
  changed[0].positions[1].x += 1e-4f;
  EXPECT_NE(key, solutionKey(changed, s));
  changed = room;
  changed[2].twoSided = true;
  EXPECT_NE(key, solutionKey(changed, s));
  RadiositySettings other = s;
  other.hemicubeResolution = 64;
  EXPECT_NE(key, solutionKey(room, other));
  other = s;
  other.method = FormFactorMethod::kRayCast;
  EXPECT_NE(key, solutionKey(room, other));
  // Names and the cache budget do not change the answer.
  changed = room;
  changed[0].name = "renamed";
  EXPECT_EQ(key, solutionKey(changed, s));
  other = s;
  other.rowCacheBytes = 1;
  EXPECT_EQ(key, solutionKey(room, other));
  EXPECT_EQ(keyToHex(0x0123456789abcdefull), "0123456789abcdef");
}

TEST(SolutionSerialization, RoundTripsExactly) {
  const RadiositySolution solution = solveRadiosity(cornellLikeRoom(), quick());
  const auto bytes = serializeSolution(solution);
  const RadiositySolution back = deserializeSolution(bytes);
  EXPECT_EQ(serializeSolution(back), bytes);
  EXPECT_EQ(back.key, solution.key);
  EXPECT_EQ(back.report.message, solution.report.message);
  EXPECT_EQ(back.patchCount(), solution.patchCount());
  EXPECT_EQ(back.patchRadiosity[7], solution.patchRadiosity[7]);
  EXPECT_EQ(back.layout[5][1].firstFront, solution.layout[5][1].firstFront);
}

TEST(SolutionSerialization, RefusesDamagedBytesWithTheFieldAndOffset) {
  const auto bytes = serializeSolution(solveRadiosity(cornellLikeRoom(), quick()));
  // Every truncation is refused, never a crash.
  for (size_t size = 0; size < bytes.size(); size += 1 + size / 7) {
    std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + size);
    EXPECT_THROW(deserializeSolution(cut), RadiosityError) << size;
  }
  try {
    deserializeSolution(std::vector<uint8_t>(bytes.begin(), bytes.begin() + 30));
    FAIL();
  } catch (const RadiosityError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated at offset"), std::string::npos) << e.what();
  }
  auto wrong = bytes;
  wrong[0] = 'X';
  EXPECT_THROW(deserializeSolution(wrong), RadiosityError);
  wrong = bytes;
  wrong.push_back(0);
  EXPECT_THROW(deserializeSolution(wrong), RadiosityError);
  // A NaN where a radiosity should be: find the first patch_radiosity float after the vertices.
  RadiositySolution s = deserializeSolution(bytes);
  s.patchRadiosity[0].x = std::numeric_limits<float>::quiet_NaN();
  try {
    deserializeSolution(serializeSolution(s));
    FAIL();
  } catch (const RadiosityError& e) {
    EXPECT_NE(std::string(e.what()).find("'patch_radiosity'"), std::string::npos) << e.what();
  }
}

TEST(SolutionCache, SolvesOnceAndReadsBackFromDisk) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("tessera-radiosity-cache-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto room = cornellLikeRoom();
  int solves = 0;
  std::shared_ptr<const RadiositySolution> first;
  {
    SolutionCache cache(dir);
    const uint64_t key = solutionKey(room, quick());
    first = cache.findOrSolve(key, [&] {
      ++solves;
      return solveRadiosity(room, quick());
    });
    EXPECT_EQ(cache.findOrSolve(key,
                                [&] {
                                  ++solves;
                                  return solveRadiosity(room, quick());
                                }),
              first);
    EXPECT_TRUE(std::filesystem::exists(cache.pathFor(key)));
  }
  EXPECT_EQ(solves, 1);
  SolutionCache fresh(dir);
  const auto fromDisk = solveRadiosityCached(room, quick(), fresh);
  EXPECT_EQ(serializeSolution(*fromDisk), serializeSolution(*first));
  // A damaged file is ignored, not trusted.
  { std::ofstream(fresh.pathFor(12345), std::ios::binary) << "garbage"; }
  SolutionCache another(dir);
  EXPECT_EQ(another.find(12345), nullptr);
  std::filesystem::remove_all(dir);
}

TEST(SolutionCache, ConcurrentCallersForOneKeySolveOnce) {
  // Local-farm workers prepare the same frame at the same time; only one may pay for the solve.
  const auto room = cornellLikeRoom();
  SolutionCache cache;
  const uint64_t key = solutionKey(room, quick());
  std::atomic<int> solves{0};
  std::vector<std::shared_ptr<const RadiositySolution>> got(4);
  std::vector<std::thread> callers;
  for (size_t i = 0; i < got.size(); ++i)
    callers.emplace_back([&, i] {
      got[i] = cache.findOrSolve(key, [&] {
        ++solves;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));  // others arrive meanwhile
        return solveRadiosity(room, quick());
      });
    });
  for (auto& t : callers) t.join();
  EXPECT_EQ(solves.load(), 1);
  for (const auto& g : got) EXPECT_EQ(g, got[0]);
  // A failed solve reaches its caller and is not cached: the next call solves again.
  const uint64_t other = key + 1;
  EXPECT_THROW(cache.findOrSolve(other, []() -> RadiositySolution { throw RadiosityError("x"); }),
               RadiosityError);
  EXPECT_NE(cache.findOrSolve(other, [&] { return solveRadiosity(room, quick()); }), nullptr);
}

TEST(RadiosityLookup, InterpolatesBetweenVertexValues) {
  const auto room = cornellLikeRoom();
  const RadiositySolution solution = solveRadiosity(room, quick());
  const TriangleLayout& layout = solution.layout[0][0];
  const int n = layout.divisions;
  ASSERT_GT(n, 1);
  // At a grid vertex the lookup is that vertex's value; halfway along a patch edge, the mean.
  const auto& up = solution.patchVertices[layout.firstFront + gridPatchOffset(n, 1, 1, false)];
  const RadiositySample atCorner =
      lookupRadiosity(solution, 0, 0, 1.0f / n + 1e-6f, 1.0f / n + 1e-6f);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(atCorner.radiosity[c], solution.vertexRadiosity[up[0]][c], 1e-4);
  const RadiositySample halfway = lookupRadiosity(solution, 0, 0, 1.5f / n, 1.0f / n + 1e-6f);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(halfway.radiosity[c],
                0.5f * (solution.vertexRadiosity[up[0]][c] + solution.vertexRadiosity[up[1]][c]),
                1e-4);
  // Inside a down triangle: the patch is the down one of that cell.
  const RadiositySample down = lookupRadiosity(solution, 0, 0, 1.8f / n, 1.8f / n);
  EXPECT_EQ(down.patch, layout.firstFront + gridPatchOffset(n, 1, 1, true));
  // Out of range ids are refused, wild barycentrics clamped.
  EXPECT_THROW(lookupRadiosity(solution, 9, 0, 0.1f, 0.1f), RadiosityError);
  EXPECT_THROW(lookupRadiosity(solution, 0, 2, 0.1f, 0.1f), RadiosityError);
  EXPECT_GE(lookupRadiosity(solution, 0, 0, 5.0f, -3.0f).patch, 0);
}

TEST(RadiosityLookup, ByPointEqualsByBarycentrics) {
  const auto room = cornellLikeRoom();
  const RadiositySolution solution = solveRadiosity(room, quick());
  const RadiositySurface& back = room[2];
  const auto& t = back.triangles[1];
  for (float u : {0.05f, 0.3f, 0.6f}) {
    const float v = 0.25f * (1.0f - u);
    const Imath::V3f p =
        back.positions[t[0]] * (1.0f - u - v) + back.positions[t[1]] * u + back.positions[t[2]] * v;
    // Slightly off the plane, as a ray hit would be.
    const RadiositySample byPoint =
        lookupRadiosityAt(solution, back, 2, 1, p + Imath::V3f(0, 0, -1e-4f));
    const RadiositySample byBary = lookupRadiosity(solution, 2, 1, u, v);
    EXPECT_EQ(byPoint.patch, byBary.patch);
    EXPECT_NEAR(byPoint.radiosity.y, byBary.radiosity.y, 1e-4f * byBary.radiosity.y);
  }
}

TEST(RadiosityLookup, NoSeamAtATJunction) {
  // One flat surface of a small and a large triangle sharing the edge (1,0)-(0,1): cut into 3 and
  // 8 divisions, so the large one's 7 inner edge vertices sit between the small one's.
  RadiositySurface floor;
  floor.name = "floor";
  floor.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {3, 0, 3}};
  floor.triangles = {{0, 2, 1}, {1, 2, 3}};
  floor.reflectivity = Imath::C3f(0.6f);
  const std::vector<RadiositySurface> scene = {
      floor, quad({0.2f, 1, 0.2f}, {0.3f, 0, 0}, {0, 0, 0.3f}, Imath::C3f(0.0f), Imath::C3f(5.0f))};
  RadiositySettings s = quick();
  s.patchSize = 0.5;
  const PatchMesh mesh = buildPatchMesh(scene, s.patchSize, s.maxPatches);
  ASSERT_EQ(mesh.layout[0][0].divisions, 4);
  ASSERT_EQ(mesh.layout[0][1].divisions, 8);
  EXPECT_EQ(mesh.tJunctions.size(), 4u);  // the odd ones of 8; the even ones coincide
  const RadiositySolution solution = solveRadiosity(scene, s);
  // Triangle 0 is (0,0,0), (0,0,1), (1,0,0): the edge is u + v = 1 from (0,0,1) to (1,0,0).
  // Triangle 1 is (1,0,0), (0,0,1), (3,0,3): the same edge is u in [0, 1], v = 0.
  for (float x : {0.05f, 0.2f, 0.31f, 0.5f, 0.77f, 0.93f}) {
    // The point (x, 0, 1 - x) on the shared edge.
    const RadiositySample small = lookupRadiosity(solution, 0, 0, 1.0f - x, x);
    const RadiositySample large = lookupRadiosity(solution, 0, 1, 1.0f - x, 0.0f);
    EXPECT_NEAR(small.radiosity.x, large.radiosity.x, 1e-5f * small.radiosity.x) << x;
    EXPECT_GT(small.radiosity.x, 0.0f);
  }
}

TEST(RadiosityLookup, FurnaceIsUniformEverywhere) {
  auto box = closedBox(1.0f, Imath::C3f(0.5f));
  for (auto& f : box) f.emission = Imath::C3f(1.0f);
  RadiositySettings s = quick();
  s.solver = RadiositySolver::kGaussSeidel;
  const RadiositySolution solution = solveRadiosity(box, s);
  for (int face = 0; face < 6; ++face)
    for (float u : {0.0f, 0.13f, 0.5f, 0.77f})
      for (float v : {0.0f, 0.2f}) {
        const RadiositySample b = lookupRadiosity(solution, face, 1, u, v * (1.0f - u));
        EXPECT_NEAR(b.radiosity.x, 2.0f, 2e-4f);
        // Emission 1, direct 0.5 (half of the emission comes back once), the rest indirect.
        EXPECT_NEAR(b.indirect.x, 0.5f, 2e-4f);
      }
}

TEST(RadiosityLookup, DirectLightIsKeptApart) {
  // An emitter (rho 0) facing a grey receiver: all light at the receiver is direct.
  std::vector<RadiositySurface> pair = {
      quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, Imath::C3f(0.0f), Imath::C3f(4.0f)),
      quad({0, 0, 1}, {0, 1, 0}, {1, 0, 0}, Imath::C3f(0.5f))};
  RadiositySettings s = quick();
  s.shootingThreshold = 1e-6;
  for (RadiositySolver solver : {RadiositySolver::kProgressive, RadiositySolver::kGaussSeidel}) {
    s.solver = solver;
    RadiositySolution solution = solveRadiosity(pair, s);
    for (size_t i = 0; i < solution.patchCount(); ++i) {
      EXPECT_NEAR(solution.patchIndirect(i).x, 0.0f, 1e-6f) << toString(solver);
      EXPECT_NEAR(solution.patchRadiosity[i].x,
                  solution.patchEmission[i].x + solution.patchDirect[i].x, 1e-6f);
    }
    // A third, reflecting wall adds light that bounced first: indirect at the receiver.
    auto triple = pair;
    triple.push_back(quad({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, Imath::C3f(0.8f)));
    solution = solveRadiosity(triple, s);
    double indirect = 0.0;
    for (size_t i = 0; i < solution.patchCount(); ++i) indirect += solution.patchIndirect(i).x;
    EXPECT_GT(indirect, 0.01) << toString(solver);
    const RadiositySample sample = lookupRadiosity(solution, 1, 0, 0.3f, 0.3f);
    EXPECT_GT(sample.indirect.x, 0.0f);
    EXPECT_LT(sample.indirect.x, sample.radiosity.x);
  }
}

TEST(RadiosityLookup, TwoSidedSurfacesHaveTwoSides) {
  // A two-sided sheet lit from its front only: the back stays dark.
  RadiositySurface sheet = quad({0, 0, 1}, {0, 1, 0}, {1, 0, 0}, Imath::C3f(0.5f));
  sheet.twoSided = true;
  std::vector<RadiositySurface> scene = {
      quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, Imath::C3f(0.0f), Imath::C3f(1.0f)), sheet};
  const RadiositySolution solution = solveRadiosity(scene, quick());
  EXPECT_GT(lookupRadiosity(solution, 1, 0, 0.3f, 0.3f, false).radiosity.x, 0.05f);
  EXPECT_EQ(lookupRadiosity(solution, 1, 0, 0.3f, 0.3f, true).radiosity.x, 0.0f);
  EXPECT_EQ(lookupRadiosity(solution, 0, 0, 0.3f, 0.3f, true).patch, -1);
}

// Reflected power of a solution, sum over patches and channels of (B - E) A, with the ambient
// term standing in for what is still unshot (as the renderer's lookups add it).
double reflectedPowerWithAmbient(const RadiositySolution& solution, const PatchMesh& mesh) {
  double sum = 0.0;
  for (size_t k = 0; k < mesh.patches.size(); ++k) {
    const Imath::C3f b = solution.patchRadiosity[k] - solution.patchEmission[k] +
                         solution.patchReflectivity[k] * solution.ambient;
    sum += (b.x + b.y + b.z) * mesh.patches[k].area;
  }
  return sum;
}

TEST(RadiosityAmbient, StandsInForTheUnshotPowerOfAnOpenRoom) {
  // The room's open front lets part of every shot escape: the ambient term must not assume that
  // all of the unshot power comes back (Cohen's closed room), or an early stop renders too
  // bright. Stopped at 20% unshot, the stand-in must bring the reflected power within 3% of the
  // converged solve's (measured 0.6% high; with f = 1, Cohen's closed-room term, 12.5% high).
  const auto room = cornellLikeRoom();
  RadiositySettings s = quick();
  s.patchSize = 0.2;
  s.shootingThreshold = 1e-4;
  const RadiositySolution converged = solveRadiosity(room, s);
  s.shootingThreshold = 0.2;
  const RadiositySolution early = solveRadiosity(room, s);
  const PatchMesh mesh = buildPatchMesh(room, s.patchSize, s.maxPatches);
  ASSERT_EQ(mesh.patches.size(), converged.patchCount());
  EXPECT_GT(early.report.unshotFraction, 0.1);
  EXPECT_LT(early.report.landedFraction, 0.9);
  EXPECT_GT(early.report.landedFraction, 0.5);
  const double reference = reflectedPowerWithAmbient(converged, mesh);
  const double estimate = reflectedPowerWithAmbient(early, mesh);
  std::printf("reflected power: converged %.6g, early with ambient %.6g (landed %.3f)\n", reference,
              estimate, early.report.landedFraction);
  EXPECT_NEAR(estimate, reference, 0.03 * reference);

  // In a closed box nearly every shot lands: the term is Cohen's.
  auto box = closedBox(1.0f, Imath::C3f(0.5f));
  box[1].emission = Imath::C3f(1.0f);
  s.shootingThreshold = 0.2;
  EXPECT_GT(solveRadiosity(box, s).report.landedFraction, 0.99);
}

TEST(RadiositySolve, SnapshotsComeAfterEveryKShots) {
  std::vector<int64_t> shots;
  SnapshotObserver observer{5,
                            [&](const RadiositySolution& s) { shots.push_back(s.report.shots); }};
  RadiositySettings settings = quick();
  settings.shootersPerRound = 1;  // snapshots fall between rounds
  const RadiositySolution solution = solveRadiosity(cornellLikeRoom(), settings, observer);
  ASSERT_GE(shots.size(), 2u);
  for (size_t k = 0; k < shots.size(); ++k) EXPECT_EQ(shots[k], static_cast<int64_t>(5 * (k + 1)));
  EXPECT_LE(shots.back(), solution.report.shots);
}

TEST(RadiositySolve, EmptyAndDarkScenesSolveToZero) {
  const RadiositySolution empty = solveRadiosity({}, quick());
  EXPECT_EQ(empty.patchCount(), 0u);
  EXPECT_TRUE(empty.report.converged);
  EXPECT_NE(empty.report.message.find("no patch emits"), std::string::npos);
  auto dark = cornellLikeRoom();
  dark[5].emission = Imath::C3f(0.0f);
  const RadiositySolution solution = solveRadiosity(dark, quick());
  for (const auto& b : solution.patchRadiosity) EXPECT_EQ(b, Imath::C3f(0.0f));
}

TEST(RadiositySolve, RefusesBadSettingsByName) {
  RadiositySettings s = quick();
  s.hemicubeResolution = 33;
  try {
    solveRadiosity(cornellLikeRoom(), s);
    FAIL();
  } catch (const RadiosityError& e) {
    EXPECT_NE(std::string(e.what()).find("hemicube_resolution = 33"), std::string::npos);
  }
  s = quick();
  s.solver = RadiositySolver::kGaussSeidel;
  s.maxMatrixPatches = 10;
  EXPECT_THROW(solveRadiosity(cornellLikeRoom(), s), RadiosityError);
}

}  // namespace
}  // namespace tessera::radiosity::testing
