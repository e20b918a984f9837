// The anisotropic gloss lobe: energy conservation (albedo <= 1), a pdf that integrates to 1,
// samples distributed as pdf() says and consistent with eval(), and anisotropy that follows
// the tangent frame.
#include "renderer/textures/anisotropic_gloss_lobe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "renderer/textures/texture_error.h"
#include "tests/textures/test_random.h"

namespace tessera::textures {
namespace {

using testing::TestRandom;
constexpr double kPi = std::numbers::pi;

Imath::V3f fromAngles(double theta, double phi) {
  return Imath::V3f(static_cast<float>(std::sin(theta) * std::cos(phi)),
                    static_cast<float>(std::sin(theta) * std::sin(phi)),
                    static_cast<float>(std::cos(theta)));
}

// Midpoint quadrature over the sphere (or the upper hemisphere) in (cos theta, phi), which
// has a uniform solid-angle measure.
template <typename F>
double integrateSphere(F f, int cosSteps, int phiSteps, bool upperOnly) {
  const double zLo = upperOnly ? 0.0 : -1.0;
  const double dz = (1.0 - zLo) / cosSteps, dphi = 2 * kPi / phiSteps;
  double sum = 0.0;
  for (int i = 0; i < cosSteps; ++i) {
    const double z = zLo + (i + 0.5) * dz;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    for (int j = 0; j < phiSteps; ++j) {
      const double phi = (j + 0.5) * dphi;
      sum += f(Imath::V3f(static_cast<float>(r * std::cos(phi)),
                          static_cast<float>(r * std::sin(phi)), static_cast<float>(z)));
    }
  }
  return sum * dz * dphi;
}

struct Case {
  float nu, nv, thetaO, phiO;
};
const Case kCases[] = {
    {10, 100, 0.3f, 0.4f}, {100, 10, 0.7f, 1.3f}, {40, 40, 0.5f, 0.0f}, {5, 60, 0.4f, 2.2f}};

TEST(AnisotropicGlossLobe, PdfIntegratesToOneOverTheSphere) {
  for (const Case& c : kCases) {
    const AnisotropicGlossLobe lobe({c.nu, c.nv, Imath::C3f(1.0f)}, TangentFrame{});
    const Imath::V3f wo = fromAngles(c.thetaO, c.phiO);
    const double total =
        integrateSphere([&](const Imath::V3f& wi) { return lobe.pdf(wo, wi); }, 3000, 1500, false);
    EXPECT_NEAR(total, 1.0, 0.01) << "nu " << c.nu << " nv " << c.nv;
  }
}

TEST(AnisotropicGlossLobe, AlbedoNeverExceedsOne) {
  // Fresnel of a perfect reflector (F = 1) is the worst case; grazing wo included.
  for (float nu : {1.0f, 10.0f, 100.0f}) {
    for (float nv : {1.0f, 30.0f}) {
      const AnisotropicGlossLobe lobe({nu, nv, Imath::C3f(1.0f)}, TangentFrame{});
      for (double thetaO : {0.0, 0.6, 1.2, 1.5}) {
        const Imath::V3f wo = fromAngles(thetaO, 0.7);
        const double albedo = integrateSphere(
            [&](const Imath::V3f& wi) { return lobe.eval(wo, wi)[0] * wi.z; }, 1000, 700, true);
        EXPECT_LE(albedo, 1.0 + 1e-3) << nu << " " << nv << " " << thetaO;
        EXPECT_GT(albedo, 0.0);
      }
    }
  }
}

TEST(AnisotropicGlossLobe, SamplesFollowPdfAndAgreeWithEval) {
  const Case c = kCases[0];
  const AnisotropicGlossLobe lobe({c.nu, c.nv, Imath::C3f(0.8f, 0.6f, 0.4f)}, TangentFrame{});
  const Imath::V3f wo = fromAngles(c.thetaO, c.phiO);
  // Region: the cap of directions within 0.25 rad of the mirror direction.
  const Imath::V3f mirror(-wo.x, -wo.y, wo.z);
  const float capCos = std::cos(0.25f);
  const double inCap = integrateSphere(
      [&](const Imath::V3f& wi) { return wi.dot(mirror) > capCos ? lobe.pdf(wo, wi) : 0.0f; }, 3000,
      1500, false);
  TestRandom random(12);
  const int count = 200000;
  int hits = 0;
  double estimate = 0.0;
  for (int i = 0; i < count; ++i) {
    const LobeSample s = lobe.sample(wo, random.uniform(), random.uniform());
    if (s.pdf == 0.0f) continue;
    ASSERT_NEAR(s.pdf, lobe.pdf(wo, s.wi), 1e-3f * s.pdf);
    const Imath::C3f f = lobe.eval(wo, s.wi);
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(s.value[k], f[k], 1e-4f * (f[k] + 1e-3f));
    if (s.wi.dot(mirror) > capCos) ++hits;
    estimate += f[0] * s.wi.z / s.pdf;
  }
  const double fraction = static_cast<double>(hits) / count;
  const double sigma = std::sqrt(inCap * (1 - inCap) / count);
  EXPECT_NEAR(fraction, inCap, 4 * sigma + 1e-3);
  // The importance-sampled albedo matches quadrature of f cos.
  const double albedo = integrateSphere(
      [&](const Imath::V3f& wi) { return lobe.eval(wo, wi)[0] * wi.z; }, 1500, 1000, true);
  EXPECT_NEAR(estimate / count, albedo, 0.01 * albedo);
}

TEST(AnisotropicGlossLobe, SwappingExponentsEqualsTurningTheFrameAQuarter) {
  const TangentFrame frame{};
  const TangentFrame turned{{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}};
  const AnisotropicGlossLobe a({80, 8, Imath::C3f(1.0f)}, frame);
  const AnisotropicGlossLobe b({8, 80, Imath::C3f(1.0f)}, turned);
  TestRandom random(3);
  for (int i = 0; i < 200; ++i) {
    const Imath::V3f wo = fromAngles(random.uniform(0, 1.3f), random.uniform(0, 6.28f));
    const Imath::V3f wi = fromAngles(random.uniform(0, 1.3f), random.uniform(0, 6.28f));
    EXPECT_NEAR(a.pdf(wo, wi), b.pdf(wo, wi), 1e-4f * (a.pdf(wo, wi) + 1e-3f));
  }
  // And the lobe is genuinely anisotropic: tilting the half vector by 0.4 rad along T
  // (nu = 80, tight) loses far more density than the same tilt along B (nv = 8, wide):
  // the ratio is cos(0.4)^(80 - 8), about 0.003.
  const Imath::V3f wo(0, 0, 1);
  const Imath::V3f alongT = fromAngles(0.8, 0.0), alongB = fromAngles(0.8, kPi / 2);
  EXPECT_LT(a.pdf(wo, alongT), 0.1f * a.pdf(wo, alongB));
}

TEST(AnisotropicGlossLobe, RejectsNegativeExponentsNamingThem) {
  try {
    AnisotropicGlossLobe({-1.0f, 10.0f, Imath::C3f(1.0f)}, TangentFrame{});
    FAIL() << "expected TextureError";
  } catch (const TextureError& e) {
    EXPECT_NE(std::string(e.what()).find("exponent_u -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(AnisotropicGlossLobe({1.0f, 1.0f, Imath::C3f(1.5f)}, TangentFrame{}), TextureError);
}

}  // namespace
}  // namespace tessera::textures
