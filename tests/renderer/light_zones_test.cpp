// Cook's zone weights (LightZones) and the area light's samples against the scalar code they
// replaced, written out here with Vec3s: the vectorised weights must give the same bits, so that
// renders do not change.
#include "renderer/light_zones.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "renderer/lights.h"
#include "tests/renderer/planar_shapes.h"

namespace tessera {
namespace {
using namespace tessera::testing;

namespace reference {
float emittingCosine(const PlanarShape& s, bool twoSided, const Vec3& wi) {
  float cosL = -wi.dot(s.normal);
  return twoSided ? std::fabs(cosL) : cosL;
}

std::vector<Vec3> centres(const PlanarShape& s, int grid) {
  std::vector<Vec3> c;
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i)
      c.push_back(s.pointAt(Vec2((i + 0.5f) / grid, (j + 0.5f) / grid)));
  return c;
}

float zoneWeights(const std::vector<Vec3>& centres, const PlanarShape& s, bool twoSided,
                  const Vec3& p, const Vec3& n, std::vector<float>& weights) {
  const int zones = static_cast<int>(centres.size());
  weights.assign(zones, 0);
  float total = 0;
  for (int z = 0; z < zones; ++z) {
    Vec3 d = centres[z] - p;
    float dist2 = std::max(d.length2(), 1e-30f);
    Vec3 w = d / std::sqrt(dist2);
    float cosL = emittingCosine(s, twoSided, w);
    float cosS = n.length2() > 0 ? std::max(0.0f, w.dot(n)) : 1.0f;
    weights[z] = std::max(0.0f, cosL) * cosS / dist2;
    total += weights[z];
  }
  float floorW = total > 0 ? 0.1f * total / zones : 1.0f;
  total = 0;
  for (int z = 0; z < zones; ++z) {
    weights[z] += floorW;
    total += weights[z];
  }
  return total;
}

// AreaLight::sample with the scalar zone weights.
std::optional<LightSample> sample(const PlanarShape& s, bool twoSided, int grid, const Vec3& p,
                                  const Vec3& n, float uZone, Vec2 u) {
  const int zones = grid * grid;
  std::vector<float> weights;
  const float total = zoneWeights(centres(s, grid), s, twoSided, p, n, weights);
  if (!(total > 0)) return std::nullopt;
  float target = uZone * total;
  int zone = 0;
  float acc = 0;
  for (; zone < zones - 1; ++zone) {
    if (acc + weights[zone] > target) break;
    acc += weights[zone];
  }
  float zoneProb = weights[zone] / total;
  int zi = zone % grid, zj = zone / grid;
  Vec3 q = s.pointAt(Vec2((zi + u.x) / grid, (zj + u.y) / grid));
  Vec3 d = q - p;
  float dist2 = d.length2();
  if (!(dist2 > 0)) return std::nullopt;
  float dist = std::sqrt(dist2);
  Vec3 wi = d / dist;
  float cosL = emittingCosine(s, twoSided, wi);
  if (cosL <= 0) return std::nullopt;
  float pdfArea = zoneProb * zones / s.area;
  Color c = Color(1, 1, 1) * (cosL / (dist2 * pdfArea));
  return LightSample{q, wi, dist, c, pdfArea * dist2 / cosL};
}
}  // namespace reference

bool sameBits(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

struct Shape {
  const char* name;
  PlanarShape shape;
};

std::vector<Shape> shapes() {
  return {{"parallelogram", parallelogramShape({-1, 2, 3}, {2, 0, 0.3f}, {0.2f, 0, 2})},
          {"disk", diskShape({0, 2, 4}, {0, -1, 0.2f}, 1)},
          {"triangle", triangleShape({-1, 2, 3}, {1, 2, 3.5f}, {0.2f, 2.2f, 5})}};
}

// Shading points around and on the light (in its plane too, where cosines round either way),
// with and without a receiver normal.
struct Point {
  Vec3 p, n;
};
std::vector<Point> points(const PlanarShape& s, int count) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uni(-3.0f, 3.0f);
  std::vector<Point> out;
  for (int i = 0; i < count; ++i) {
    Vec3 p = i % 5 == 0 ? s.pointAt(Vec2(0.5f, 0.5f)) + Vec3(uni(rng), 0, uni(rng)) * 0.5f
                        : Vec3(uni(rng), uni(rng), uni(rng)) + Vec3(0, 2, 4);
    if (i % 5 == 0) p -= s.normal * (s.normal.dot(p - s.a));  // in the light's plane
    Vec3 n = i % 7 == 0 ? Vec3(0, 0, 0) : Vec3(uni(rng), uni(rng), uni(rng)).normalized();
    out.push_back({p, n});
  }
  return out;
}

TEST(LightZones, WeightsAreTheScalarLoopsBits) {
  for (const Shape& shape : shapes())
    for (bool twoSided : {false, true})
      for (int grid : {1, 2, 3, 4, 5, 8, 64}) {
        const std::vector<Vec3> centres = reference::centres(shape.shape, grid);
        LightZones zones(centres, shape.shape.normal, twoSided);
        ASSERT_EQ(zones.count(), grid * grid);
        std::vector<float> weights(LightZones::kMaxZones), expected;
        for (const Point& pt : points(shape.shape, grid == 64 ? 20 : 200)) {
          const float want =
              reference::zoneWeights(centres, shape.shape, twoSided, pt.p, pt.n, expected);
          const float total = zones.weigh(pt.p, pt.n, weights.data());
          ASSERT_TRUE(sameBits(total, want)) << shape.name << " grid " << grid;
          for (int z = 0; z < grid * grid; ++z) {
            ASSERT_TRUE(sameBits(weights[z], expected[z]))
                << shape.name << " grid " << grid << " zone " << z;
          }
        }
      }
}

TEST(LightZones, NoZonesOrTooManyWeighNothing) {
  float weights[1];
  EXPECT_EQ(LightZones({}, Vec3(0, 0, 1), false).weigh(Vec3(0, 0, 0), Vec3(0, 0, 1), weights),
            0.0f);
  std::vector<Vec3> tooMany(LightZones::kMaxZones + 1, Vec3(0, 0, 1));
  std::vector<float> buffer(tooMany.size());
  EXPECT_EQ(
      LightZones(tooMany, Vec3(0, 0, -1), false).weigh(Vec3(0, 0, 0), Vec3(0, 0, 1), buffer.data()),
      0.0f);
}

TEST(LightZones, AreaLightSamplesAreTheScalarCodesBits) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  for (const Shape& shape : shapes())
    for (bool twoSided : {false, true})
      for (int zones : {1, 4, 16, 64}) {
        AreaLight light(shape.shape, Color(1, 1, 1), twoSided, zones);
        const int grid = static_cast<int>(std::lround(std::sqrt(static_cast<float>(zones))));
        for (const Point& pt : points(shape.shape, 100))
          for (int k = 0; k < 20; ++k) {
            // The zone sample at the ends of [0, 1) too, where the walk stops at the last zone.
            const float uZone = k == 0 ? 0.0f : k == 1 ? 0.99999994f : uni(rng);
            const Vec2 u(uni(rng), uni(rng));
            auto got = light.sample(pt.p, pt.n, uZone, u);
            auto want = reference::sample(shape.shape, twoSided, grid, pt.p, pt.n, uZone, u);
            ASSERT_EQ(got.has_value(), want.has_value()) << shape.name << " zones " << zones;
            if (!got) continue;
            for (int c = 0; c < 3; ++c) {
              ASSERT_TRUE(sameBits(got->point[c], want->point[c])) << shape.name;
              ASSERT_TRUE(sameBits(got->wi[c], want->wi[c])) << shape.name;
              ASSERT_TRUE(sameBits(got->contribution[c], want->contribution[c])) << shape.name;
            }
            ASSERT_TRUE(sameBits(got->distance, want->distance));
            ASSERT_TRUE(sameBits(got->pdf, want->pdf)) << shape.name << " zones " << zones;
          }
      }
}

}  // namespace
}  // namespace tessera
