// Every BSDF: its sampling density integrates to one, sampled directions follow that density,
// and its albedo (the expected sample weight) never exceeds one.
#include <gtest/gtest.h>

#include "renderer/materials.h"
#include "renderer/util/hash.h"
#include "renderer/util/sampling.h"

namespace tessera {
namespace {

Material makeTestMaterial(float kd, float ks, float n, bool mirror = false, float t = 0,
                          float gloss = 0) {
  v1::Material p;
  p.set_name("m");
  p.mutable_diffuse()->set_r(kd);
  p.mutable_diffuse()->set_g(kd);
  p.mutable_diffuse()->set_b(kd);
  p.mutable_specular()->set_r(ks);
  p.mutable_specular()->set_g(ks);
  p.mutable_specular()->set_b(ks);
  p.set_shininess(n);
  p.set_mirror(mirror);
  p.mutable_transmission()->set_r(t);
  p.mutable_transmission()->set_g(t);
  p.mutable_transmission()->set_b(t);
  p.set_transmission_gloss(gloss);
  return makeMaterial(p);
}

Vec3 direction(float cosTheta, float phi) {
  float s = std::sqrt(std::max(0.0f, 1 - cosTheta * cosTheta));
  return Vec3(s * std::cos(phi), s * std::sin(phi), cosTheta);
}

// Midpoint integration of the density over the sphere in (cos theta, phi).
double integratePdf(const Bsdf& bsdf, const Vec3& wo, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      float z = -1.0f + 2.0f * (i + 0.5f) / n;
      float phi = 2 * kPi * (j + 0.5f) / (2 * n);
      sum += bsdf.pdf(wo, direction(z, phi));
    }
  return sum * (2.0 / n) * (2 * M_PI / (2 * n));
}

struct Case {
  const char* name;
  float kd, ks, n;
};

class NonDeltaBsdf : public ::testing::TestWithParam<Case> {};

TEST_P(NonDeltaBsdf, PdfIntegratesToOneAndSamplesFollowIt) {
  const Case c = GetParam();
  Material m = makeTestMaterial(c.kd, c.ks, c.n);
  Bsdf bsdf(m, Vec3(0, 0, 1), Vec3(0, 0, 1), true);
  for (float cosO : {0.95f, 0.5f, 0.1f}) {
    Vec3 wo = direction(cosO, 0.3f);
    EXPECT_NEAR(integratePdf(bsdf, wo, 800), 1.0, 0.01) << c.name << " cosO " << cosO;
    // Histogram in cos(theta) of sampled directions against the integrated density. Sampled
    // directions below the surface are absorbed, so they are counted from the density alone.
    const int bins = 8, samples = 200000;
    std::vector<double> hist(bins, 0), expect(bins, 0);
    double albedo = 0;
    for (int k = 0; k < samples; ++k) {
      float u0 = hashToUnitFloat(hashValues(1, k, 0));
      Vec2 u(hashToUnitFloat(hashValues(1, k, 1)), hashToUnitFloat(hashValues(1, k, 2)));
      auto s = bsdf.sample(wo, u0, u);
      if (!s) continue;
      albedo += s->weight.x;
      EXPECT_GT(s->wi.z, 0);
      int b = std::min(bins - 1, static_cast<int>(s->wi.z * bins));
      hist[b] += 1.0 / samples;
    }
    albedo /= samples;
    EXPECT_LE(albedo, 1.0 + 0.01) << c.name;
    EXPECT_GT(albedo, 0.0);
    const int n = 400;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 2 * n; ++j) {
        float z = (i + 0.5f) / n;
        float phi = 2 * kPi * (j + 0.5f) / (2 * n);
        int b = std::min(bins - 1, static_cast<int>(z * bins));
        expect[b] += bsdf.pdf(wo, direction(z, phi)) * (1.0 / n) * (2 * M_PI / (2 * n));
      }
    for (int b = 0; b < bins; ++b)
      EXPECT_NEAR(hist[b], expect[b], 0.01 + 0.03 * expect[b]) << c.name << " bin " << b;
  }
}

INSTANTIATE_TEST_SUITE_P(Lobes, NonDeltaBsdf,
                         ::testing::Values(Case{"lambert", 0.8f, 0, 0},
                                           Case{"phong10", 0, 0.9f, 10},
                                           Case{"phong200", 0, 0.9f, 200},
                                           Case{"mixed", 0.5f, 0.4f, 30}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Bsdf, NormalisedPhongAlbedoAtNormalIncidenceIsItsReflectivity) {
  // The (n + 2) / (2 pi) normalisation: at normal incidence the lobe reflects exactly Ks
  // (apart from the sliver below the horizon, negligible at n = 50).
  Material m = makeTestMaterial(0, 0.7f, 50);
  Bsdf bsdf(m, Vec3(0, 0, 1), Vec3(0, 0, 1), true);
  double sum = 0;
  const int n = 400000;
  for (int k = 0; k < n; ++k) {
    auto s = bsdf.sample(
        Vec3(0, 0, 1), 0.5f,
        Vec2(hashToUnitFloat(hashValues(2, k, 1)), hashToUnitFloat(hashValues(2, k, 2))));
    if (s) sum += s->weight.x;
  }
  EXPECT_NEAR(sum / n, 0.7, 0.01);
}

TEST(Bsdf, AlbedoNeverExceedsOneForAnyMaterialOrAngle) {
  std::vector<Material> ms = {makeTestMaterial(0.99f, 0, 0),
                              makeTestMaterial(0.5f, 0.5f, 5),
                              makeTestMaterial(0, 1, 1),
                              makeTestMaterial(0, 1, 0, true),
                              makeTestMaterial(0, 0, 0, false, 1, 0),
                              makeTestMaterial(0, 0, 0, false, 1, 50)};
  for (size_t i = 0; i < ms.size(); ++i) {
    for (bool front : {true, false}) {
      Bsdf bsdf(ms[i], Vec3(0, 0, 1), Vec3(0, 0, 1), front);
      for (float cosO : {1.0f, 0.7f, 0.2f, 0.01f}) {
        Vec3 wo = direction(cosO, 1.0f);
        if (!front) wo = -wo;
        double sum = 0;
        const int n = 50000;
        for (int k = 0; k < n; ++k) {
          auto s = bsdf.sample(
              wo, hashToUnitFloat(hashValues(3, k, 0)),
              Vec2(hashToUnitFloat(hashValues(3, k, 1)), hashToUnitFloat(hashValues(3, k, 2))));
          if (s) sum += maxComponent(s->weight);
        }
        EXPECT_LE(sum / n, 1.0 + 0.02) << "material " << i << " front " << front << " cos " << cosO;
      }
    }
  }
}

TEST(Bsdf, FresnelMatchesKnownValues) {
  // Normal incidence: ((n - 1) / (n + 1))^2 = 0.04 for glass; total internal reflection inside.
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.0f / 1.5f), 0.04f, 1e-5f);
  EXPECT_FLOAT_EQ(fresnelDielectric(0.1f, 1.5f), 1.0f);
  EXPECT_NEAR(fresnelDielectric(0.0f, 1.0f / 1.5f), 1.0f, 1e-5f);  // grazing
}

TEST(Bsdf, RefractionObeysSnell) {
  Material glass = makeTestMaterial(0, 0, 0, false, 1, 0);
  Bsdf bsdf(glass, Vec3(0, 0, 1), Vec3(0, 0, 1), true);
  Vec3 wo = direction(std::cos(0.6f), 0.0f);
  // uLobe just below 1 picks refraction (F is small at this angle).
  auto s = bsdf.sample(wo, 0.999f, Vec2(0.5f, 0.5f));
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->transmitted);
  float sinI = std::sin(0.6f);
  float sinT = std::sqrt(s->wi.x * s->wi.x + s->wi.y * s->wi.y);
  EXPECT_NEAR(sinI, 1.5f * sinT, 1e-5f);
  EXPECT_LT(s->wi.z, 0);
}

}  // namespace
}  // namespace tessera
