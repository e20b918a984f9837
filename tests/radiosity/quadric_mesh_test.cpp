// Spheres and disks meshed for radiosity: the mesh follows the exact surface (vertices on it,
// areas converge, front sides outward), and a point of the exact surface maps back to the
// triangle under it.
#include "renderer/radiosity/quadric_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {
namespace {

constexpr double kPi = 3.14159265358979323846;

double area(const QuadricMesh& mesh) {
  double sum = 0;
  for (const auto& t : mesh.triangles) {
    const auto& p = mesh.positions;
    sum += 0.5 * (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).length();
  }
  return sum;
}

Imath::V3f pointOn(const QuadricMesh& mesh, const QuadricMeshPoint& at) {
  const auto& t = mesh.triangles[at.triangle];
  const auto& p = mesh.positions;
  return p[t[0]] * (1 - at.u - at.v) + p[t[1]] * at.u + p[t[2]] * at.v;
}

float longestEdge(const QuadricMesh& mesh) {
  float longest = 0;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, (mesh.positions[t[k]] - mesh.positions[t[(k + 1) % 3]]).length());
  return longest;
}

TEST(QuadricMesh, SphereVerticesLieOnItAndFacesPointOut) {
  const Imath::V3f c(1, -2, 0.5f);
  const QuadricMesh mesh = meshSphere(c, 0.5f, 0.1);
  EXPECT_GE(mesh.segments, 8);
  for (const auto& p : mesh.positions) EXPECT_NEAR((p - c).length(), 0.5, 1e-5);
  for (const auto& t : mesh.triangles) {
    const auto& p = mesh.positions;
    const Imath::V3f n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    EXPECT_GT(n.dot((p[t[0]] + p[t[1]] + p[t[2]]) / 3.0f - c), 0);
  }
  // Inscribed, so a little less than 4 pi r^2; edges of about the asked length.
  EXPECT_LT(area(mesh), 4 * kPi * 0.25);
  EXPECT_GT(area(mesh), 0.97 * 4 * kPi * 0.25);
  EXPECT_LT(longestEdge(mesh), 0.1 * 1.5);
  // Finer edges, closer area.
  EXPECT_GT(area(meshSphere(c, 0.5f, 0.02)), 0.998 * 4 * kPi * 0.25);
}

TEST(QuadricMesh, DiskCoversItsAreaOnItsNormalSide) {
  const Imath::V3f c(0, 1, 0), n(0, -2, 0);
  const QuadricMesh mesh = meshDisk(c, n, 0.3f, 0.05);
  for (const auto& t : mesh.triangles) {
    const auto& p = mesh.positions;
    const Imath::V3f normal = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    EXPECT_LT(normal.y, 0) << "front side along the disk's normal";
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[t[k]].y, 1.0, 1e-6);
  }
  EXPECT_LT(area(mesh), kPi * 0.09);
  EXPECT_GT(area(mesh), 0.98 * kPi * 0.09);
}

TEST(QuadricMesh, PointsOnTheSphereMapToTheTriangleUnderThem) {
  const Imath::V3f c(0.2f, 0.1f, -0.3f);
  const QuadricMesh mesh = meshSphere(c, 2.0f, 0.4);
  std::mt19937 random(7);
  std::normal_distribution<float> gauss;
  const float tolerance = 0.02f * longestEdge(mesh);
  for (int k = 0; k < 2000; ++k) {
    Imath::V3f d(gauss(random), gauss(random), gauss(random));
    d.normalize();
    const QuadricMeshPoint at = locateOnQuadric(mesh, c + d * 2.0f);
    ASSERT_GE(at.triangle, 0);
    ASSERT_LT(at.triangle, static_cast<int>(mesh.triangles.size()));
    EXPECT_GE(at.u, 0);
    EXPECT_GE(at.v, 0);
    EXPECT_LE(at.u + at.v, 1.0f + 1e-6f);
    // The mesh point lies on the ray from the centre through the surface point.
    const Imath::V3f q = pointOn(mesh, at) - c;
    EXPECT_LT((q.normalized() - d).length() * 2.0f, tolerance) << "direction " << k;
  }
  // Vertices map to themselves.
  for (size_t v = 0; v < mesh.positions.size(); v += 7) {
    const QuadricMeshPoint at = locateOnQuadric(mesh, mesh.positions[v]);
    EXPECT_LT((pointOn(mesh, at) - mesh.positions[v]).length(), 1e-4f) << "vertex " << v;
  }
}

TEST(QuadricMesh, PointsOnTheDiskMapToThemselves) {
  const Imath::V3f c(1, 2, 3), n(1, 1, 0);
  const QuadricMesh mesh = meshDisk(c, n, 1.0f, 0.1);
  std::mt19937 random(3);
  std::uniform_real_distribution<float> unit(0, 1);
  for (int k = 0; k < 2000; ++k) {
    // Inside the inscribed polygon, where the mesh and the disk agree exactly.
    const float rho =
        0.99f * std::cos(static_cast<float>(kPi) / mesh.segments) * std::sqrt(unit(random));
    const float phi = 2 * static_cast<float>(kPi) * unit(random);
    const Imath::V3f p =
        c + mesh.axisU * (rho * std::cos(phi)) + mesh.axisV * (rho * std::sin(phi));
    const QuadricMeshPoint at = locateOnQuadric(mesh, p);
    EXPECT_LT((pointOn(mesh, at) - p).length(), 1e-4f) << "point " << k;
  }
}

TEST(QuadricMesh, BadSizesAreRefused) {
  EXPECT_THROW(meshSphere({0, 0, 0}, 0.0f, 0.1), RadiosityError);
  EXPECT_THROW(meshSphere({0, 0, 0}, 1.0f, 0.0), RadiosityError);
  EXPECT_THROW(meshDisk({0, 0, 0}, {0, 0, 0}, 1.0f, 0.1), RadiosityError);
}

}  // namespace
}  // namespace tessera::radiosity
