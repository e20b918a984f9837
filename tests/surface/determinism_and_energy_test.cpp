// A scene with every kind of surface detail (image map, solid texture, bump, anisotropic lobe,
// environment map light) renders to the same bytes whatever the threads and tiles, and the
// anisotropic lobe conserves energy in the environment furnace.
#include "renderer/prepared_frame.h"
// (the proto-including header first; see surface_scenes.h)

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstring>

#include "renderer/frame_renderer.h"
#include "renderer/textures/anisotropic_gloss_lobe.h"
#include "tests/surface/surface_scenes.h"

namespace tessera {
namespace {
using namespace tessera::testing;
using namespace tessera::surface_testing;

void writeSky(const std::filesystem::path& file) {
  writeRgbImage(
      file, 32, 16,
      [](int x, int y, float* c) {
        const bool sun = x == 10 && y == 4;
        c[0] = sun ? 80.0f : 0.4f + 0.02f * y;
        c[1] = sun ? 75.0f : 0.5f;
        c[2] = sun ? 70.0f : 0.9f - 0.03f * y;
      },
      OIIO::TypeDesc::FLOAT);
}

v1::Scene everything() {
  v1::Scene s;
  setCamera(s, vec(0, 1, -4), vec(0, 0.5, 0), 48, 32, 40);
  auto* img = s.add_materials();
  img->set_name("painted");
  *img->mutable_diffuse() = rgb(0.9, 0.9, 0.9);
  img->set_map_kd("paint.png");
  img->set_bump("paint.png");
  img->set_bump_scale(0.05);
  auto* wood = s.add_materials();
  wood->set_name("wood");
  wood->mutable_procedural()->set_kind(v1::ProceduralTexture::PROCEDURAL_WOOD);
  *wood->mutable_procedural()->mutable_color_a() = rgb(0.7, 0.5, 0.3);
  *wood->mutable_procedural()->mutable_color_b() = rgb(0.4, 0.2, 0.1);
  wood->mutable_procedural()->set_frequency(6);
  auto* metal = s.add_materials();
  metal->set_name("brushed");
  *metal->mutable_specular() = rgb(0.9, 0.9, 0.9);
  metal->mutable_anisotropic()->set_exponent_u(200);
  metal->mutable_anisotropic()->set_exponent_v(10);
  metal->mutable_anisotropic()->set_grain_source(v1::AnisotropicGloss::GRAIN_RADIAL);
  addQuad(s, "painted", vec(-3, 0, -3), vec(0, 0, 6), vec(6, 0, 0));
  addSphere(s, "wood", vec(-0.8, 0.5, 0), 0.5);
  addSphere(s, "brushed", vec(0.8, 0.5, 0), 0.5);
  s.mutable_environment()->set_map("sky.exr");
  s.mutable_render()->set_samples_per_pixel(4);
  return s;
}

TEST(SurfaceDeterminism, ThreadsAndTileSizesDoNotChangeOneBit) {
  TempDirectory dir;
  writeSky(dir / "sky.exr");
  writeRgbImage(
      dir / "paint.png", 16, 16,
      [](int x, int y, float* c) {
        c[0] = (x + y) % 3 ? 0.9f : 0.2f;
        c[1] = 0.5f;
        c[2] = y % 2 ? 0.1f : 0.8f;
      },
      OIIO::TypeDesc::UINT8);
  v1::Scene s = everything();
  for (auto integrator : {v1::INTEGRATOR_DISTRIBUTED, v1::INTEGRATOR_PATH}) {
    s.mutable_render()->set_integrator(integrator);
    PreparedFrame frame(s, dir.path(), 0);
    ImageBuffer a, b;
    tbb::task_arena one(1), two(2);
    one.execute([&] { a = renderFrame(frame, 8); });
    two.execute([&] { b = renderFrame(frame, 32); });
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)))
        << v1::Integrator_Name(integrator);
    double sum = 0;
    for (float v : a.pixels) sum += v;
    EXPECT_GT(sum, 0);
  }
}

TEST(AnisotropicFurnace, BrushedSphereUnderUnitEnvironmentRendersToTheLobesAlbedo) {
  // Under radiance 1 a convex sphere's pixel is the lobe's directional albedo for its view:
  // never above 1, and at the centre (normal incidence) the albedo the lobe itself integrates
  // to.
  v1::Scene s;
  setCamera(s, vec(0, 0, -4), vec(0, 0, 0), 24, 24, 20);
  auto* metal = s.add_materials();
  metal->set_name("brushed");
  *metal->mutable_specular() = rgb(0.9, 0.9, 0.9);
  metal->mutable_anisotropic()->set_exponent_u(300);
  metal->mutable_anisotropic()->set_exponent_v(5);
  addSphere(s, "brushed", vec(0, 0, 0), 1);
  *s.mutable_environment()->mutable_color() = rgb(1, 1, 1);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_PATH);
  s.mutable_render()->set_samples_per_pixel(256);
  s.mutable_render()->set_max_depth(16);
  PreparedFrame frame(s, ".", 0);
  ImageBuffer img = renderFrame(frame, 8);
  RegionStats r = regionStats(img, 0, 0, 0, img.width, img.height,
                              [&](int x, int y) { return img.at(x, y, 3) == 1.0f; });
  ASSERT_GT(r.count, 50);
  EXPECT_LE(r.mean, 1.0 + 1e-3);
  textures::AnisotropicGlossParameters p;
  p.exponentU = 300;
  p.exponentV = 5;
  p.specular = Imath::C3f(0.9f, 0.9f, 0.9f);
  textures::AnisotropicGlossLobe lobe(p, textures::TangentFrame{});
  const Vec3 normal(0, 0, 1);
  double albedo = 0;
  const int n = 512;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      textures::LobeSample ls = lobe.sample(normal, (i + 0.5f) / n, (j + 0.5f) / n);
      if (ls.pdf > 0) albedo += ls.value.x * ls.wi.z / ls.pdf;
    }
  albedo /= double(n) * n;
  RegionStats centre = regionStats(img, 0, 10, 10, 14, 14);
  EXPECT_NEAR(centre.mean, albedo, 0.02 * albedo);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y, 3) == 1.0f) {
        EXPECT_LE(img.at(x, y, 0), 1.02f) << x << "," << y;
      }
}

}  // namespace
}  // namespace tessera
