// A ray spawned from a surface never hits that surface again, at any scene scale.
#include <gtest/gtest.h>

#include "renderer/prepared_frame.h"
#include "renderer/util/hash.h"
#include "renderer/util/sampling.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

class SelfIntersection : public ::testing::TestWithParam<double> {};

TEST_P(SelfIntersection, SpawnedRaysLeaveTheirSurface) {
  const double k = GetParam();
  v1::Scene s;
  setCamera(s, vec(0, 0.5 * k, -3 * k), vec(0, 0, 0), 32, 32, 60);
  addDiffuse(s, "white", 0.5);
  // A tilted plane and a sphere, both far from the origin relative to their size.
  addQuad(s, "white", vec(-10 * k, -1 * k, -10 * k), vec(20 * k, 0.3 * k, 0), vec(0, 0, 20 * k));
  addSphere(s, "white", vec(0.3 * k, 0.2 * k, 0.1 * k), 0.7 * k);
  PreparedFrame frame(s, ".", 0);
  int hits = 0, selfHits = 0;
  for (int i = 0; i < 4000; ++i) {
    // Points on the surfaces, found by rays from the camera.
    Ray r =
        frame.camera().generateRay(32 * hashToUnitFloat(hashValues(k, i, 0)),
                                   32 * hashToUnitFloat(hashValues(k, i, 1)), Vec2(0.5f, 0.5f), 0);
    auto hit = frame.intersect(r);
    if (!hit) continue;
    ++hits;
    Frame f = Frame::fromNormal(hit->ng);
    for (int j = 0; j < 8; ++j) {
      // Directions over the hemisphere, including grazing ones (cos down to 1e-3), and the
      // other hemisphere (transmission).
      Vec2 u(hashToUnitFloat(hashValues(k, i, j, 2)), hashToUnitFloat(hashValues(k, i, j, 3)));
      Vec3 local = sampleCosineHemisphere(u);
      if (j == 0) local = Vec3(0.9995f, 0, 0.001f).normalized();
      Vec3 dir = f.toWorld(local);
      if (j >= 6) dir = -dir;
      Ray spawned = frame.spawnRay(*hit, dir, 0);
      auto second = frame.intersect(spawned);
      // Planes and convex spheres: leaving outwards never meets the same object; leaving
      // inwards a sphere is met only at its far side.
      if (second && second->object == hit->object) {
        bool inwardSphere = j >= 6 && hit->object == 1;
        if (!inwardSphere || second->t < 1e-3 * k) ++selfHits;
      }
    }
  }
  EXPECT_GT(hits, 2000);
  EXPECT_EQ(selfHits, 0) << "scale " << k;
}

INSTANTIATE_TEST_SUITE_P(Scales, SelfIntersection, ::testing::Values(1e-4, 1.0, 1e6));

TEST(SelfIntersection, ShadowRaysFromAContactPointDoNotLeak) {
  // A sphere resting on a plane: the floor right next to the contact is shadowed from a light
  // straight above, at every scale.
  for (double k : {1e-4, 1.0, 1e6}) {
    v1::Scene s;
    setCamera(s, vec(0, 2 * k, -4 * k), vec(0, 0, 0), 16, 16, 40);
    addDiffuse(s, "white", 0.5);
    addQuad(s, "white", vec(-5 * k, 0, -5 * k), vec(0, 0, 10 * k), vec(10 * k, 0, 0));
    addSphere(s, "white", vec(0, 1 * k, 0), 1 * k);
    PreparedFrame frame(s, ".", 0);
    Vec3 p(static_cast<float>(0.05 * k), 0, 0);
    Vec3 n(0, 1, 0);
    EXPECT_TRUE(frame.occluded(p, n, Vec3(0, 1, 0), static_cast<float>(10 * k), 0)) << k;
    Vec3 q(static_cast<float>(1.5 * k), 0, 0);
    EXPECT_FALSE(frame.occluded(q, n, Vec3(0, 1, 0), static_cast<float>(10 * k), 0)) << k;
  }
}

}  // namespace
}  // namespace tessera
