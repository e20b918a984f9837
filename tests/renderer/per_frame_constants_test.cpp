// What the renderer computes once per frame instead of once per ray must agree with the per-ray
// formulas it replaced: triangle normals tabulated at build time, and camera rays from
// per-frame reciprocals instead of divisions.
#include <gtest/gtest.h>

#include <cmath>

#include "renderer/camera.h"
#include "renderer/scene_geometry.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

Mesh twoTriangles() {
  Mesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  m.indices = {0, 1, 2, 1, 3, 2};
  m.triangleMaterial = {0, 0};
  return m;
}

TEST(OrientedFaceNormals, UnitNormalsOfTheWindingWithoutVertexNormals) {
  std::vector<Vec3> n = orientedFaceNormals(twoTriangles());
  ASSERT_EQ(n.size(), 2u);
  for (const Vec3& v : n) EXPECT_EQ(v, Vec3(0, 0, 1));
}

TEST(OrientedFaceNormals, TurnedToTheSideOfTheAuthorsNormals) {
  Mesh m = twoTriangles();
  // Vertex normals against the winding on every vertex: both faces flip.
  m.normals.assign(4, Vec3(0.1f, 0, -1));
  std::vector<Vec3> n = orientedFaceNormals(m);
  for (const Vec3& v : n) EXPECT_EQ(v, Vec3(0, 0, -1));
  // Along the winding: kept.
  m.normals.assign(4, Vec3(0, 0.2f, 1));
  for (const Vec3& v : orientedFaceNormals(m)) EXPECT_EQ(v, Vec3(0, 0, 1));
}

TEST(OrientedFaceNormals, SkewedAndTinyTrianglesAreUnitLength) {
  Mesh m;
  // At 1e-4 and 1e6 scale, and a sliver: the cross product's length varies over 1e20.
  m.positions = {Vec3(0, 0, 0),          Vec3(3e-4f, 1e-4f, 0),  Vec3(1e-4f, 2e-4f, 1e-4f),
                 Vec3(1e6f, 1e6f, 1e6f), Vec3(2e6f, 1e6f, 1e6f), Vec3(1e6f, 3e6f, 1.5e6f),
                 Vec3(0, 0, 0),          Vec3(1, 0, 0),          Vec3(0.5f, 1e-6f, 0)};
  m.indices = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  for (const Vec3& v : orientedFaceNormals(m)) EXPECT_NEAR(v.length(), 1.0f, 1e-6f);
}

// The per-ray formula generateRay used before its per-frame constants, in double throughout.
Imath::V3d referenceDirection(const v1::Camera& c, double fx, double fy) {
  Imath::V3d pos(c.position().x(), c.position().y(), c.position().z());
  Imath::V3d at(c.look_at().x(), c.look_at().y(), c.look_at().z());
  Imath::V3d forward = (at - pos).normalized();
  Imath::V3d right = forward.cross(Imath::V3d(0, 1, 0)).normalized();
  Imath::V3d up = right.cross(forward);
  const double tanHalf = static_cast<float>(std::tan(0.5 * c.fov_degrees() * M_PI / 180.0));
  const double aspect = static_cast<double>(c.width()) / c.height();
  double sx = (2.0 * fx / c.width() - 1.0) * tanHalf * aspect;
  double sy = (1.0 - 2.0 * fy / c.height()) * tanHalf;
  return (forward + sx * right + sy * up).normalized();
}

TEST(CameraConstants, RaysAgreeWithThePerRayDivisionsToAFloatUlp) {
  // Odd sizes (reciprocals inexact) and camera positions at 1e-4 and 1e6 scale.
  for (double scale : {1e-4, 1.0, 1e6}) {
    v1::Scene s;
    setCamera(s, vec(0.3 * scale, 0.2 * scale, -2 * scale), vec(0.1 * scale, 0, 0), 333, 217, 47);
    Camera camera(s.camera(), 0, 0);
    for (int y = 0; y < 217; y += 7)
      for (int x = 0; x < 333; x += 5) {
        const float fx = x + 0.37f, fy = y + 0.81f;
        Ray r = camera.generateRay(fx, fy, Vec2(0.5f, 0.5f), 0);
        Imath::V3d ref = referenceDirection(s.camera(), fx, fy);
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(r.direction[k], ref[k], 1.2e-7 * std::max(1.0, std::fabs(ref[k])))
              << "scale " << scale << " pixel " << x << "," << y;
        EXPECT_NEAR(r.direction.length(), 1.0f, 2e-7f);
      }
  }
}

}  // namespace
}  // namespace tessera
