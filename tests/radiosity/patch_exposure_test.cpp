// Exposed patch areas (patch_exposure.h): what a closed object standing on a surface, or a panel
// hung just in front of it, hides is left out of the patches' areas, and the radiosity beside
// such an object is that of the free floor around it.
#include "renderer/radiosity/patch_exposure.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "renderer/radiosity/form_factor_row.h"
#include "renderer/radiosity/hemicube.h"
#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/radiosity_lookup.h"
#include "renderer/radiosity/radiosity_solve.h"
#include "tests/radiosity/test_scenes.h"

namespace tessera::radiosity {
namespace {
using namespace tessera::radiosity::testing;

const Imath::V3f X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);

// The unit floor [0,1] x {0} x [0,1], facing up. Triangle 0 holds x <= z, triangle 1 x >= z.
RadiositySurface floorQuad(Imath::C3f rho = Imath::C3f(0.5f)) {
  RadiositySurface s = quad(Imath::V3f(0.0f), Z, X, rho);
  s.name = "floor";
  return s;
}

// An axis-aligned box [lo, hi] standing on the floor: top and four sides facing out, no bottom
// (as the Cornell box's blocks are modelled).
std::vector<RadiositySurface> standingBox(Imath::V3f lo, Imath::V3f hi,
                                          Imath::C3f rho = Imath::C3f(0.5f)) {
  const Imath::V3f d = hi - lo;
  const Imath::V3f w = X * d.x, h = Y * d.y, l = Z * d.z;
  return {quad(Imath::V3f(lo.x, hi.y, lo.z), l, w, rho), quad(lo, h, w, rho),
          quad(Imath::V3f(lo.x, lo.y, hi.z), w, h, rho), quad(lo, l, h, rho),
          quad(Imath::V3f(hi.x, lo.y, lo.z), h, l, rho)};
}

double areaOf(const PatchMesh& mesh, int surface) {
  double a = 0.0;
  for (const Patch& p : mesh.patches)
    if (p.surface == surface) a += p.area;
  return a;
}

TEST(PatchExposure, TheFloorUnderABoxIsLeftOutOfItsArea) {
  std::vector<RadiositySurface> scene = {floorQuad()};
  const auto box = standingBox({0.3f, 0.0f, 0.2f}, {0.6f, 0.3f, 0.5f});
  scene.insert(scene.end(), box.begin(), box.end());
  const PatchMesh mesh = buildPatchMesh(scene, 1.0 / 16, 1 << 20);
  // The footprint is 0.3 x 0.3; its edges cross patches, which the 16 samples per patch resolve
  // to 1/32 of a patch each on average.
  EXPECT_NEAR(areaOf(mesh, 0), 1.0 - 0.09, 0.004);
  // The box's own faces are free: every one of them sees the room.
  EXPECT_NEAR(areaOf(mesh, 1), 0.09, 1e-6);
  for (int side = 2; side <= 5; ++side) EXPECT_NEAR(areaOf(mesh, side), 0.09, 1e-6) << side;
}

TEST(PatchExposure, PatchesWithNothingOverThemKeepTheirAreaAndCentreBitForBit) {
  // A table top 0.1 above the floor hides none of it: light reaches under it from the side.
  RadiositySurface top = quad(Imath::V3f(0.2f, 0.1f, 0.2f), Z * 0.6f, X * 0.6f, Imath::C3f(0.5f));
  const PatchMesh alone = buildPatchMesh({floorQuad()}, 1.0 / 8, 1 << 20);
  const PatchMesh withTable = buildPatchMesh({floorQuad(), top}, 1.0 / 8, 1 << 20);
  ASSERT_GE(withTable.patches.size(), alone.patches.size());
  for (size_t i = 0; i < alone.patches.size(); ++i) {
    EXPECT_EQ(withTable.patches[i].area, alone.patches[i].area) << i;
    EXPECT_EQ(withTable.patches[i].centre, alone.patches[i].centre) << i;
  }
}

TEST(PatchExposure, APanelJustInFrontOfAWallHidesTheWallBehindIt) {
  // A wall x = 0 facing +x, and a one-sided light panel 1 mm (of a 1 m wall) in front of it.
  RadiositySurface wall = quad(Imath::V3f(0.0f), Y, Z, Imath::C3f(0.5f));
  RadiositySurface panel = quad(Imath::V3f(0.001f, 0.25f, 0.25f), Y * 0.5f, Z * 0.5f,
                                Imath::C3f(0.0f), Imath::C3f(5.0f));
  const PatchMesh mesh = buildPatchMesh({wall, panel}, 1.0 / 16, 1 << 20);
  // Within a grazing ray's reach of the panel's edge (1 mm / tan 5 degrees = 11.4 mm) the wall
  // is free: the hidden area is 0.25 less at most that band along the panel's 2 m of edge.
  const double band = 2.0 * 0.001 / 0.08748866;
  EXPECT_GT(areaOf(mesh, 0), 1.0 - 0.25 - 0.004);
  EXPECT_LT(areaOf(mesh, 0), 1.0 - 0.25 + band + 0.004);
  EXPECT_NEAR(areaOf(mesh, 1), 0.25, 1e-6);
}

TEST(PatchExposure, ACentreUnderTheBoxMovesToTheFreePart) {
  std::vector<RadiositySurface> scene = {floorQuad()};
  const auto box = standingBox({0.3f, 0.0f, 0.2f}, {0.6f, 0.3f, 0.5f});
  scene.insert(scene.end(), box.begin(), box.end());
  const PatchMesh mesh = buildPatchMesh(scene, 1.0 / 4, 1 << 20);
  int partial = 0;
  for (const Patch& p : mesh.patches) {
    if (p.surface != 0) continue;
    const double whole = geometricArea(mesh, p);
    const bool under =
        p.centre.x > 0.3f && p.centre.x < 0.6f && p.centre.z > 0.2f && p.centre.z < 0.5f;
    if (p.area < 0.99 * whole && p.area > 0.5 * whole / 64) {
      // Partly hidden: the centre (the hemicube's origin) is on the free part.
      ++partial;
      EXPECT_FALSE(under) << p.centre;
    }
    if (p.area >= whole) {
      EXPECT_EQ(p.area, whole);
    }
  }
  EXPECT_GT(partial, 0);
}

// A leg standing in the middle of a patch: the free part surrounds it, so the mean of the free
// points is inside the leg; the centre is a free point instead.
TEST(PatchExposure, ACentreStaysOutOfALegInTheMiddleOfItsPatch) {
  std::vector<RadiositySurface> scene = {floorQuad()};
  // The floor's triangle x >= z holds (0.7, 0.3); a 6 cm leg there.
  const auto leg = standingBox({0.64f, 0.0f, 0.24f}, {0.76f, 0.5f, 0.36f});
  scene.insert(scene.end(), leg.begin(), leg.end());
  const PatchMesh mesh = buildPatchMesh(scene, 2.0, 100);
  for (const Patch& p : mesh.patches) {
    if (p.surface != 0) continue;
    const bool inLeg =
        p.centre.x > 0.64f && p.centre.x < 0.76f && p.centre.z > 0.24f && p.centre.z < 0.36f;
    EXPECT_FALSE(inLeg) << p.centre;
  }
}

// Beside a thin closed slab (2 mm high) the floor gets the light it would get without the slab:
// the slab blocks almost nothing, it only covers the floor. With whole patch areas, the patches
// its edges cross came out up to half as bright, and their vertices darkened the free floor.
void expectTheFloorBesideAThinSlabAsBrightAsWithoutIt(FormFactorMethod method) {
  RadiositySurface light =
      quad(Imath::V3f(-0.1f, 1.0f, -0.1f), X * 1.2f, Z * 1.2f, Imath::C3f(0.0f), Imath::C3f(10.0f));
  std::vector<RadiositySurface> bare = {floorQuad(), light};
  std::vector<RadiositySurface> slab = bare;
  const auto box = standingBox({0.3f, 0.0f, 0.2f}, {0.6f, 0.002f, 0.5f});
  slab.insert(slab.end(), box.begin(), box.end());
  RadiositySettings settings;
  settings.patchSize = 1.0 / 12;
  settings.hemicubeResolution = 48;
  settings.hemicubeOrigins = 1;
  settings.method = method;
  const RadiositySolution without = solveRadiosity(bare, settings);
  const RadiositySolution with = solveRadiosity(slab, settings);
  // What is left: the Gouraud vertices under the slab, which only hidden patches share, are
  // dark, and a patch the edge crosses interpolates towards them (measured one centimetre out:
  // +1.0% to -5.4%, against -31% to -35% with whole areas).
  constexpr double kTolerance = 0.06;
  // Points on the free floor just outside each edge of the footprint, and a far one.
  const Imath::V3f points[] = {{0.61f, 0.0f, 0.35f},
                               {0.29f, 0.0f, 0.35f},
                               {0.45f, 0.0f, 0.19f},
                               {0.45f, 0.0f, 0.51f},
                               {0.9f, 0.0f, 0.9f}};
  for (const Imath::V3f& p : points) {
    const int triangle = p.x <= p.z ? 0 : 1;
    const float b0 = lookupRadiosityAt(without, bare[0], 0, triangle, p).radiosity.x;
    const float b1 = lookupRadiosityAt(with, slab[0], 0, triangle, p).radiosity.x;
    ASSERT_GT(b0, 0.0f);
    std::printf("(%.2f, %.2f): B %.4f beside the slab, %.4f without it\n", p.x, p.z, b1, b0);
    EXPECT_NEAR(b1, b0, kTolerance * b0) << p;
  }
}

TEST(PatchExposure, TheFloorBesideAThinSlabIsAsBrightAsWithoutIt) {
  expectTheFloorBesideAThinSlabAsBrightAsWithoutIt(FormFactorMethod::kHemicube);
}

// Ray-cast rows integrate over the whole receiver and source triangles (hidden points see
// nothing); over the exposed areas they give the same free-part radiosity.
TEST(PatchExposure, TheFloorBesideAThinSlabIsAsBrightAsWithoutItWithRayCastFormFactors) {
  expectTheFloorBesideAThinSlabAsBrightAsWithoutIt(FormFactorMethod::kRayCast);
}

// With several hemicube origins a shooter integrates over its area; on a patch partly under a
// box the origins inside the box shot into it and their share of the patch's power was lost.
// In a closed room nothing escapes: every free origin's rays land on a patch.
TEST(PatchExposure, APartlyHiddenShooterLosesNoPowerIntoTheObject) {
  std::vector<RadiositySurface> room = closedBox(1.0f, Imath::C3f(0.5f));
  const auto box = standingBox({0.3f, 0.0f, 0.2f}, {0.6f, 0.3f, 0.5f});
  room.insert(room.end(), box.begin(), box.end());
  const PatchMesh mesh = buildPatchMesh(room, 1.0 / 4, 1 << 20);
  const PatchScene scene(mesh);
  const HemicubeFormFactors hemicube(scene, 32, 4);
  int tested = 0;
  for (size_t i = 0; i < mesh.patches.size(); ++i) {
    const Patch& p = mesh.patches[i];
    const double share = p.area / geometricArea(mesh, p);
    if (p.surface != 0 || share < 0.2 || share > 0.8) continue;
    FormFactorRow row;
    hemicube.computeRow(static_cast<int>(i), row);
    EXPECT_LT(row.escaped, 0.02) << "patch " << i << ", free share " << share;
    ++tested;
  }
  EXPECT_GT(tested, 0);
}

TEST(PatchExposure, EnclosedPointIsDecidedByTheGrazingRaysToo) {
  const PatchMesh mesh = buildPatchMesh({floorQuad()}, 1.0, 100);
  const PatchScene open(mesh);
  // Nothing over the floor: free.
  EXPECT_FALSE(enclosedPoint(open, {0.5f, 0.0f, 0.5f}, Y, X, 1e-5f));
  std::vector<RadiositySurface> scene = {floorQuad()};
  const auto box = standingBox({0.3f, 0.0f, 0.2f}, {0.6f, 0.3f, 0.5f});
  scene.insert(scene.end(), box.begin(), box.end());
  const PatchMesh boxed = buildPatchMesh(scene, 1.0, 100);
  const PatchScene closed(boxed);
  EXPECT_TRUE(enclosedPoint(closed, {0.45f, 0.0f, 0.35f}, Y, X, 1e-5f));
  EXPECT_FALSE(enclosedPoint(closed, {0.65f, 0.0f, 0.35f}, Y, X, 1e-5f));
}

}  // namespace
}  // namespace tessera::radiosity
