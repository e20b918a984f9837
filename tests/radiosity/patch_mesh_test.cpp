// Meshing surfaces into patches: areas add up, shared vertices are shared (so Gouraud averages
// are continuous), two-sided surfaces get back-facing twins, and bad input is refused with a
// message that names the surface, triangle and field.
#include "renderer/radiosity/patch_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "renderer/radiosity/radiosity_error.h"
#include "test_scenes.h"

namespace tessera::radiosity::testing {
namespace {

std::string errorOf(const std::vector<RadiositySurface>& surfaces, double patchSize = 0.25,
                    int64_t maxPatches = 1 << 20) {
  try {
    buildPatchMesh(surfaces, patchSize, maxPatches);
  } catch (const RadiosityError& e) {
    return e.what();
  }
  return "";
}

TEST(PatchMesh, AreasAddUpAndPatchesAreSmallEnough) {
  const auto room = cornellLikeRoom();
  const PatchMesh mesh = buildPatchMesh(room, 0.1, 1 << 20);
  std::vector<double> area(room.size(), 0.0);
  for (const Patch& p : mesh.patches) {
    area[p.surface] += p.area;
    for (int k = 0; k < 3; ++k) {
      const Imath::V3f e =
          mesh.vertexPositions[p.vertices[(k + 1) % 3]] - mesh.vertexPositions[p.vertices[k]];
      EXPECT_LE(e.length(), 0.1 * (1.0 + 1e-5));
    }
  }
  for (int s : {0, 2, 3, 4}) EXPECT_NEAR(area[s], 1.0, 1e-5);
  // The ceiling counts only its exposed part (patch_exposure.h): the light, a one-sided 0.3 x 0.3
  // panel 1 mm below it, hides what is above it less a band of 1 mm / tan 5 degrees along its
  // edge that grazing rays still reach.
  EXPECT_NEAR(area[1], 1.0 - 0.09 + 1.2 * 0.001 / 0.08748866, 0.004);
  EXPECT_NEAR(area[5], 0.09, 1e-6);
}

TEST(PatchMesh, NeighbouringTrianglesShareVertices) {
  // A unit quad as two triangles with n divisions has (n + 1)^2 distinct grid points, which
  // needs the diagonal's points to be identical from both sides.
  const PatchMesh mesh = buildPatchMesh({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0})}, 0.2, 1 << 20);
  const int n = mesh.layout[0][0].divisions;
  EXPECT_EQ(n, 8);  // ceil(sqrt(2) / 0.2)
  EXPECT_EQ(mesh.patches.size(), static_cast<size_t>(2 * n * n));
  EXPECT_EQ(mesh.vertexPositions.size(), static_cast<size_t>((n + 1) * (n + 1)));
}

TEST(PatchMesh, SurfacesDoNotShareVertices) {
  // Two walls meeting at an edge keep their own vertices there: creases stay sharp.
  const PatchMesh mesh = buildPatchMesh(
      {quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), quad({0, 0, 0}, {0, 1, 0}, {0, 0, 1})}, 2.0, 100);
  EXPECT_EQ(mesh.vertexPositions.size(), 8u);
}

TEST(PatchMesh, CreasesWithinOneSurfaceStaySharp) {
  // One surface folded along x = 1: at 90 degrees the two halves keep their own vertices on the
  // fold, at 10 degrees they share them.
  auto folded = [](float degrees) {
    const float a = degrees * std::numbers::pi_v<float> / 180.0f;
    RadiositySurface s;
    s.positions = {{0, 0, 0},
                   {1, 0, 0},
                   {1, 1, 0},
                   {0, 1, 0},
                   {1 + std::cos(a), 0, std::sin(a)},
                   {1 + std::cos(a), 1, std::sin(a)}};
    s.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
    return s;
  };
  const size_t sharp = buildPatchMesh({folded(90.0f)}, 2.0, 100).vertexPositions.size();
  const size_t smooth = buildPatchMesh({folded(10.0f)}, 2.0, 100).vertexPositions.size();
  EXPECT_EQ(sharp, 8u);
  EXPECT_EQ(smooth, 6u);
}

TEST(PatchMesh, GridOffsetsMatchTheLayout) {
  const PatchMesh mesh = buildPatchMesh({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0})}, 0.3, 1 << 20);
  const TriangleLayout& layout = mesh.layout[0][0];
  const int n = layout.divisions;
  int expected = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i + j < n; ++i) {
      EXPECT_EQ(gridPatchOffset(n, i, j, false), expected++);
      if (i + j < n - 1) {
        EXPECT_EQ(gridPatchOffset(n, i, j, true), expected++);
      }
    }
  }
  EXPECT_EQ(expected, gridPatchCount(n));
}

TEST(PatchMesh, TwoSidedSurfacesGetFlippedTwins) {
  RadiositySurface sheet = quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, Imath::C3f(0.5f));
  sheet.twoSided = true;
  const PatchMesh mesh = buildPatchMesh({sheet}, 0.5, 1 << 20);
  const TriangleLayout& layout = mesh.layout[0][0];
  ASSERT_GE(layout.firstBack, 0);
  const int perTriangle = gridPatchCount(layout.divisions);
  for (int k = 0; k < perTriangle; ++k) {
    const Patch& front = mesh.patches[layout.firstFront + k];
    const Patch& back = mesh.patches[layout.firstBack + k];
    EXPECT_TRUE(back.back);
    EXPECT_EQ(front.geometry, back.geometry);
    EXPECT_NEAR((front.normal + back.normal).length(), 0.0f, 1e-6f);
    EXPECT_EQ(mesh.geometryPatches[front.geometry][1], layout.firstBack + k);
  }
  EXPECT_EQ(mesh.geometry.size() * 2, mesh.patches.size());
}

TEST(PatchMesh, DegenerateTrianglesHaveNoPatches) {
  RadiositySurface s = quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  s.positions.push_back({2, 0, 0});
  s.triangles.push_back({1, 4, 1});
  const PatchMesh mesh = buildPatchMesh({s}, 0.5, 1 << 20);
  EXPECT_EQ(mesh.degenerateTriangles, 1);
  EXPECT_EQ(mesh.layout[0][2].divisions, 0);
}

TEST(PatchMesh, RefusesBadInputByName) {
  RadiositySurface s = quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  s.name = "floor";
  auto bad = s;
  bad.triangles[1][2] = 7;
  EXPECT_NE(errorOf({bad}).find("surface 0 'floor': triangle 1 uses vertex 7, expected < 4"),
            std::string::npos)
      << errorOf({bad});
  bad = s;
  bad.positions[2].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(errorOf({bad}).find("position 2 is not finite"), std::string::npos);
  bad = s;
  bad.reflectivity = Imath::C3f(0.2f, 0.2f, 1.5f);
  EXPECT_NE(errorOf({bad}).find("reflectivity.b = 1.5"), std::string::npos) << errorOf({bad});
  bad = s;
  bad.emission = Imath::C3f(-1.0f, 0.0f, 0.0f);
  EXPECT_NE(errorOf({bad}).find("emission.r = -1"), std::string::npos) << errorOf({bad});
  EXPECT_NE(errorOf({s}, 0.001, 1000).find("max_patches = 1000"), std::string::npos);
}

TEST(PatchMesh, DefaultPatchSizeFollowsTheSceneScale) {
  for (float scale : {1e-3f, 1.0f, 1e5f}) {
    const PatchMesh mesh = buildPatchMesh(closedBox(scale, Imath::C3f(0.5f)), 0.0, 1 << 20);
    EXPECT_NEAR(mesh.patchSize / scale, std::sqrt(3.0) / 16.0, 1e-6);
    EXPECT_EQ(mesh.patches.size(),
              buildPatchMesh(closedBox(1.0f, Imath::C3f(0.5f)), 0.0, 1 << 20).patches.size());
  }
}

}  // namespace
}  // namespace tessera::radiosity::testing
