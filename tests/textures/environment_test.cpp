// Environment maps: the direction <-> (u, v) convention, bilinear lookup, a pdf that
// integrates to 1, importance sampling that agrees with uniform sampling at lower variance,
// furnace estimates, file loading, and clear errors.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "renderer/textures/constant_environment.h"
#include "renderer/textures/lat_long_environment.h"
#include "renderer/textures/texture_error.h"
#include "tests/support/temp_directory.h"
#include "tests/textures/test_random.h"

namespace tessera::textures {
namespace {

using testing::TempDirectory;
using testing::TestRandom;
constexpr double kPi = std::numbers::pi;

float luminance(const Imath::C3f& c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

// A sky brighter towards the horizon with a small, very bright sun: the case importance
// sampling exists for.
std::vector<float> skyWithSun(int width, int height) {
  std::vector<float> rgb(static_cast<size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float v = (y + 0.5f) / height;
      const bool sun = (x == 20 || x == 21) && (y == 9 || y == 10);
      const float sky = 0.3f + 0.7f * (1.0f - std::fabs(2.0f * v - 1.0f));
      const size_t i = (static_cast<size_t>(y) * width + x) * 3;
      rgb[i] = sun ? 800.0f : 0.4f * sky;
      rgb[i + 1] = sun ? 700.0f : 0.6f * sky;
      rgb[i + 2] = sun ? 600.0f : 1.0f * sky;
    }
  return rgb;
}

// Integral over the sphere by midpoint quadrature in (y = cos theta, phi): a measure that is
// independent of the map's own (u, v) parameterization.
template <typename F>
double integrateSphere(F f, int ySteps, int phiSteps) {
  double sum = 0.0;
  const double dy = 2.0 / ySteps, dphi = 2 * kPi / phiSteps;
  for (int i = 0; i < ySteps; ++i) {
    const double y = -1.0 + (i + 0.5) * dy, r = std::sqrt(1 - y * y);
    for (int j = 0; j < phiSteps; ++j) {
      const double phi = (j + 0.5) * dphi;
      sum += f(Imath::V3f(static_cast<float>(r * std::cos(phi)), static_cast<float>(y),
                          static_cast<float>(r * std::sin(phi))));
    }
  }
  return sum * dy * dphi;
}

TEST(LatLongEnvironment, DirectionConventionIsYUpWithMinusZAtTheCentre) {
  auto uv = [](Imath::V3f d) { return LatLongEnvironment::directionToUv(d); };
  EXPECT_NEAR(uv({0, 0, -1}).x, 0.5f, 1e-6f);
  EXPECT_NEAR(uv({0, 0, -1}).y, 0.5f, 1e-6f);
  EXPECT_NEAR(uv({1, 0, 0}).x, 0.75f, 1e-6f);
  EXPECT_NEAR(uv({-1, 0, 0}).x, 0.25f, 1e-6f);
  EXPECT_NEAR(uv({0, 1, 0}).y, 0.0f, 1e-6f);
  EXPECT_NEAR(uv({0, -1, 0}).y, 1.0f, 1e-6f);
  TestRandom random(1);
  for (int i = 0; i < 1000; ++i) {
    const Imath::V2f p(random.uniform(0.0f, 1.0f), random.uniform(0.01f, 0.99f));
    const Imath::V3f d = LatLongEnvironment::uvToDirection(p);
    ASSERT_NEAR(d.length(), 1.0f, 1e-5f);
    const Imath::V2f back = uv(d);
    ASSERT_NEAR(std::remainder(back.x - p.x, 1.0f), 0.0f, 1e-4f);
    ASSERT_NEAR(back.y, p.y, 1e-4f);
  }
}

TEST(LatLongEnvironment, BilinearLookupReproducesTexelCentresAndInterpolates) {
  const int w = 8, h = 4;
  std::vector<float> rgb(w * h * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<float>(i % 17);
  const LatLongEnvironment env(rgb, w, h, {2.0f, 0.0f});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Imath::C3f c = env.lookupUv({(x + 0.5f) / w, (y + 0.5f) / h});
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(c[k], 2.0f * rgb[(y * w + x) * 3 + k], 1e-4f);
    }
  // Half-way between texels (1, 1) and (2, 1): their mean. Across the u seam it wraps.
  const Imath::C3f mid = env.lookupUv({2.0f / w, 1.5f / h});
  EXPECT_NEAR(mid.x, (rgb[(w + 1) * 3] + rgb[(w + 2) * 3]), 1e-4f);
  const Imath::C3f seam = env.lookupUv({0.0f, 1.5f / h});
  EXPECT_NEAR(seam.x, (rgb[(w + 0) * 3] + rgb[(w + w - 1) * 3]), 1e-4f);
}

TEST(LatLongEnvironment, RotationTurnsTheMapAboutY) {
  const std::vector<float> rgb = skyWithSun(64, 32);
  const LatLongEnvironment still(rgb, 64, 32), turned(rgb, 64, 32, {1.0f, 90.0f});
  // Right-handed 90 degrees about +y takes -z to -x.
  TestRandom random(2);
  for (int i = 0; i < 200; ++i) {
    const Imath::V3f d = LatLongEnvironment::uvToDirection({random.uniform(), random.uniform()});
    const Imath::V3f rotated(d.z, d.y, -d.x);
    const Imath::C3f a = still.radiance(d), b = turned.radiance(rotated);
    ASSERT_NEAR(a.x, b.x, 1e-3f * (1 + a.x));
  }
  EXPECT_NEAR(turned.radiance({-1, 0, 0}).z, still.radiance({0, 0, -1}).z, 1e-4f);
}

TEST(LatLongEnvironment, PdfIntegratesToOneAndMatchesSamples) {
  const LatLongEnvironment env(skyWithSun(64, 32), 64, 32);
  const double total = integrateSphere([&](const Imath::V3f& d) { return env.pdf(d); }, 2000, 2000);
  EXPECT_NEAR(total, 1.0, 0.01);
  TestRandom random(3);
  for (int i = 0; i < 5000; ++i) {
    const EnvironmentSample s = env.sample(random.uniform(), random.uniform());
    if (s.pdf == 0.0f) continue;
    ASSERT_NEAR(s.direction.length(), 1.0f, 1e-5f);
    ASSERT_NEAR(s.pdf, env.pdf(s.direction), 2e-3f * s.pdf);
    const Imath::C3f l = env.radiance(s.direction);
    ASSERT_NEAR(s.radiance.x, l.x, 1e-3f * (1 + l.x));
  }
}

struct Estimate {
  double mean = 0, variance = 0;
};

template <typename Draw>
Estimate estimate(Draw draw, int count) {
  double sum = 0, sumSquares = 0;
  for (int i = 0; i < count; ++i) {
    const double x = draw();
    sum += x;
    sumSquares += x * x;
  }
  Estimate e;
  e.mean = sum / count;
  e.variance = sumSquares / count - e.mean * e.mean;
  return e;
}

TEST(LatLongEnvironment, ImportanceSamplingAgreesWithUniformAtLowerVariance) {
  const LatLongEnvironment env(skyWithSun(64, 32), 64, 32);
  const ConstantEnvironment uniformSphere(Imath::C3f(1.0f));
  // Reference: the integral of luminance over the sphere by dense quadrature.
  const double reference =
      integrateSphere([&](const Imath::V3f& d) { return luminance(env.radiance(d)); }, 1500, 3000);
  const int count = 40000;
  TestRandom random(4);
  const Estimate uniform = estimate(
      [&] {
        const EnvironmentSample s = uniformSphere.sample(random.uniform(), random.uniform());
        return luminance(env.radiance(s.direction)) / s.pdf;
      },
      count);
  const Estimate importance = estimate(
      [&] {
        const EnvironmentSample s = env.sample(random.uniform(), random.uniform());
        return s.pdf > 0 ? luminance(s.radiance) / s.pdf : 0.0;
      },
      count);
  const double uniformError = std::sqrt(uniform.variance / count);
  const double importanceError = std::sqrt(importance.variance / count);
  EXPECT_NEAR(uniform.mean, reference, 4 * uniformError);
  EXPECT_NEAR(importance.mean, reference, 4 * importanceError + 1e-3 * reference);
  EXPECT_NEAR(importance.mean, uniform.mean, 4 * (uniformError + importanceError));
  EXPECT_LT(importance.variance, 0.05 * uniform.variance);
  RecordProperty("variance_ratio_uniform_over_importance",
                 std::to_string(uniform.variance / importance.variance));
}

// A white Lambertian surface of reflectivity rho under radiance 1 from every direction
// reflects rho: integral of L (rho / pi) cos over the hemisphere.
template <typename Env>
double furnace(const Env& env, double rho, int count) {
  TestRandom random(5);
  double sum = 0;
  for (int i = 0; i < count; ++i) {
    const EnvironmentSample s = env.sample(random.uniform(), random.uniform());
    if (s.pdf <= 0 || s.direction.y <= 0) continue;  // normal +y
    sum += s.radiance.x * rho / kPi * s.direction.y / s.pdf;
  }
  return sum / count;
}

TEST(Environment, FurnaceOfConstantRadianceReflectsRho) {
  const double rho = 0.8;
  EXPECT_NEAR(furnace(ConstantEnvironment(Imath::C3f(1.0f)), rho, 400000), rho, 0.01 * rho);
  const LatLongEnvironment white(std::vector<float>(16 * 8 * 3, 1.0f), 16, 8);
  EXPECT_NEAR(furnace(white, rho, 400000), rho, 0.01 * rho);
}

void writeImage(const std::filesystem::path& file, const std::vector<float>& rgb, int w, int h) {
  auto out = OIIO::ImageOutput::create(file.string());
  ASSERT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  ASSERT_TRUE(out->open(file.string(), spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, rgb.data())) << out->geterror();
  ASSERT_TRUE(out->close());
}

TEST(LatLongEnvironment, LoadsExrAndHdrFiles) {
  TempDirectory dir;
  const int w = 32, h = 16;
  const std::vector<float> rgb = skyWithSun(w, h);
  for (const char* name : {"env_sky.exr", "env_sky.hdr"}) {
    writeImage(dir / name, rgb, w, h);
    const LatLongEnvironment env =
        LatLongEnvironment::load(dir / name, "environment", {0.5f, 0.0f});
    ASSERT_EQ(env.width(), w);
    ASSERT_EQ(env.height(), h);
    for (int y = 0; y < h; y += 3)
      for (int x = 0; x < w; x += 5) {
        const Imath::C3f c = env.lookupUv({(x + 0.5f) / w, (y + 0.5f) / h});
        const float* texel = &rgb[(y * w + x) * 3];
        const float brightest = std::max({texel[0], texel[1], texel[2]});
        for (int k = 0; k < 3; ++k) {
          const float expected = 0.5f * texel[k];
          // EXR float is exact; Radiance RGBE keeps 8 mantissa bits of a shared exponent, so
          // its error is relative to the brightest channel.
          const bool rgbe = std::string(name).ends_with(".hdr");
          ASSERT_NEAR(c[k], expected, rgbe ? 0.5f * brightest / 128.0f : 1e-6f) << name;
        }
      }
  }
}

TEST(LatLongEnvironment, MissingOrBrokenFilesNameTheFileAndOwner) {
  TempDirectory dir;
  const std::filesystem::path missing = dir / "env_missing.hdr";
  try {
    LatLongEnvironment::load(missing, "environment");
    FAIL() << "expected TextureError";
  } catch (const TextureError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(missing.string()), std::string::npos) << message;
    EXPECT_NE(message.find("environment"), std::string::npos) << message;
    EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  }
  EXPECT_THROW(LatLongEnvironment({1, 1, 1}, 1, 1), TextureError);
  // Non-finite or negative texels are refused, naming the texel.
  std::vector<float> bad(4 * 2 * 3, 1.0f);
  bad[(1 * 4 + 2) * 3 + 1] = std::numeric_limits<float>::infinity();
  try {
    LatLongEnvironment(bad, 4, 2);
    FAIL() << "expected TextureError";
  } catch (const TextureError& e) {
    EXPECT_NE(std::string(e.what()).find("texel (x 2, y 1) channel 1 is inf"), std::string::npos)
        << e.what();
  }
  // A NaN direction (a broken ray upstream) gets no light rather than undefined behaviour.
  const LatLongEnvironment fine(std::vector<float>(4 * 2 * 3, 1.0f), 4, 2);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(fine.radiance({nan, 0, 1}), Imath::C3f(0.0f));
  EXPECT_EQ(fine.pdf({nan, 0, 1}), 0.0f);
  EXPECT_THROW(LatLongEnvironment({1, 1}, 1, 2), TextureError);
}

}  // namespace
}  // namespace tessera::textures
