// Environment lighting against closed-form answers: the furnace (a diffuse sphere under a
// uniform environment reflects exactly rho) and importance sampling (same mean as cosine
// sampling, less variance).
#include "renderer/prepared_frame.h"
// (the proto-including header first; see surface_scenes.h)

#include <gtest/gtest.h>

#include "renderer/frame_renderer.h"
#include "renderer/textures/lat_long_environment.h"
#include "tests/surface/surface_scenes.h"

namespace tessera {
namespace {
using namespace tessera::testing;
using namespace tessera::surface_testing;

// A camera looking at a unit sphere of reflectivity rho that fills the middle of the image.
v1::Scene furnaceScene(double rho, v1::Integrator integrator) {
  v1::Scene s;
  setCamera(s, vec(0, 0, -4), vec(0, 0, 0), 24, 24, 20);
  addDiffuse(s, "white", rho);
  addSphere(s, "white", vec(0, 0, 0), 1);
  s.mutable_render()->set_integrator(integrator);
  s.mutable_render()->set_samples_per_pixel(64);
  s.mutable_render()->set_max_depth(64);
  return s;
}

// Mean red over the pixels wholly on the sphere (alpha 1).
double sphereMean(const ImageBuffer& img) {
  RegionStats r = regionStats(img, 0, 0, 0, img.width, img.height,
                              [&](int x, int y) { return img.at(x, y, 3) == 1.0f; });
  EXPECT_GT(r.count, 50);
  return r.mean;
}

TEST(EnvironmentFurnace, ConstantColourLightsADiffuseSphereToItsReflectivity) {
  for (double rho : {0.5, 0.8}) {
    v1::Scene s = furnaceScene(rho, v1::INTEGRATOR_PATH);
    *s.mutable_environment()->mutable_color() = rgb(1, 1, 1);
    PreparedFrame frame(s, ".", 0);
    EXPECT_NEAR(sphereMean(renderFrame(frame, 8)), rho, 0.01 * rho) << "rho " << rho;
  }
}

TEST(EnvironmentFurnace, UniformMapLightsADiffuseSphereToItsReflectivityByEnvSampling) {
  // A map of radiance 1 goes through next-event estimation and MIS: path tracing and the
  // distributed ray tracer (direct light only, which for a convex sphere is everything) must
  // both give rho.
  TempDirectory dir;
  writeRgbImage(
      dir / "white.exr", 32, 16, [](int, int, float* c) { c[0] = c[1] = c[2] = 1.0f; },
      OIIO::TypeDesc::FLOAT);
  for (auto integrator : {v1::INTEGRATOR_PATH, v1::INTEGRATOR_DISTRIBUTED}) {
    const double rho = 0.8;
    v1::Scene s = furnaceScene(rho, integrator);
    s.mutable_environment()->set_map("white.exr");
    PreparedFrame frame(s, dir.path(), 0);
    ASSERT_NE(frame.environmentLight(), nullptr);
    EXPECT_NEAR(sphereMean(renderFrame(frame, 8)), rho, 0.01 * rho)
        << "integrator " << v1::Integrator_Name(integrator);
  }
}

// A diffuse floor seen from above under a sky with a small bright sun: importance sampling the
// map against cosine sampling of the BSDF alone.
TEST(EnvironmentImportanceSampling, SameMeanAsCosineSamplingWithLowerVariance) {
  TempDirectory dir;
  const int w = 64, h = 32;
  writeRgbImage(
      dir / "sun.exr", w, h,
      [](int x, int y, float* c) {
        const bool sun = x >= 20 && x < 23 && y >= 6 && y < 9;
        c[0] = c[1] = c[2] = sun ? 400.0f : 0.2f;
      },
      OIIO::TypeDesc::FLOAT);
  const double rho = 0.5;
  v1::Scene s;
  setCamera(s, vec(0, 1, 0), vec(0, 0, 0.001), 16, 16, 30);
  addDiffuse(s, "floor", rho);
  addQuad(s, "floor", vec(-50, 0, -50), vec(0, 0, 100), vec(100, 0, 0));
  s.mutable_render()->set_integrator(v1::INTEGRATOR_PATH);
  s.mutable_render()->set_samples_per_pixel(256);
  s.mutable_render()->set_max_depth(1);
  s.mutable_render()->mutable_output()->add_channels("variance");
  s.mutable_environment()->set_map("sun.exr");

  // Reference: rho / pi * E with E the cosine-weighted integral of the map over the upper
  // hemisphere, by a fine midpoint rule over (phi, theta).
  auto env = textures::LatLongEnvironment::load(dir / "sun.exr", "test");
  double E = 0;
  const int nTheta = 1024, nPhi = 2048;
  for (int i = 0; i < nTheta; ++i) {
    double theta = (i + 0.5) / nTheta * (M_PI / 2);
    for (int j = 0; j < nPhi; ++j) {
      double phi = (j + 0.5) / nPhi * 2 * M_PI;
      Imath::V3f d(std::sin(theta) * std::cos(phi), std::cos(theta),
                   std::sin(theta) * std::sin(phi));
      E += env.radiance(d).x * std::cos(theta) * std::sin(theta);
    }
  }
  E *= (M_PI / 2 / nTheta) * (2 * M_PI / nPhi);
  const double expected = rho / M_PI * E;

  auto render = [&](bool asLight) {
    s.mutable_environment()->set_as_light(asLight);
    PreparedFrame frame(s, dir.path(), 0);
    return renderFrame(frame, 16);
  };
  ImageBuffer sampled = render(true), cosine = render(false);
  const int iVar = sampled.channelIndex("variance.R");
  RegionStats mSampled = regionStats(sampled, 0, 0, 0, 16, 16);
  RegionStats mCosine = regionStats(cosine, 0, 0, 0, 16, 16);
  RegionStats vSampled = regionStats(sampled, iVar, 0, 0, 16, 16);
  RegionStats vCosine = regionStats(cosine, iVar, 0, 0, 16, 16);
  EXPECT_NEAR(mSampled.mean, expected, 0.01 * expected);
  // Cosine sampling finds the sun rarely: its mean is right on average but much noisier.
  EXPECT_NEAR(mCosine.mean, expected, 0.05 * expected);
  EXPECT_LT(vSampled.mean * 10, vCosine.mean) << "variance of the mean per pixel: importance "
                                              << vSampled.mean << ", cosine " << vCosine.mean;
}

}  // namespace
}  // namespace tessera
