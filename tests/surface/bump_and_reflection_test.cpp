// Bump mapping through the renderer (a zero bump scale changes no bit; a real one changes the
// shading but not the silhouette) and reflection mapping (mirror directions read the map and
// ignore what the scene would have shown).
#include "renderer/prepared_frame.h"
// (the proto-including header first; see surface_scenes.h)

#include <gtest/gtest.h>

#include <cstring>

#include "renderer/frame_renderer.h"
#include "tests/surface/surface_scenes.h"

namespace tessera {
namespace {
using namespace tessera::testing;
using namespace tessera::surface_testing;

// A glossy orange under an area light; `bumpScale` < 0 means no bump at all.
v1::Scene orange(double bumpScale) {
  v1::Scene s;
  setCamera(s, vec(0, 0.3, -3), vec(0, 0, 0), 32, 32, 40);
  auto* m = s.add_materials();
  m->set_name("peel");
  *m->mutable_diffuse() = rgb(0.7, 0.3, 0.05);
  *m->mutable_specular() = rgb(0.1, 0.1, 0.1);
  m->set_shininess(60);
  if (bumpScale >= 0) {
    m->set_bump_scale(bumpScale);
    auto* b = m->mutable_procedural_bump();
    b->set_kind(v1::ProceduralTexture::PROCEDURAL_FBM);
    b->set_frequency(1);
    b->set_noise_frequency(20);
    b->set_octaves(3);
  }
  addSphere(s, "peel", vec(0, 0, 0), 1);
  auto* l = s.add_lights()->mutable_rect();
  *l->mutable_corner() = vec(-1, 2, -2);
  *l->mutable_edge1() = vec(2, 0, 0);
  *l->mutable_edge2() = vec(0, 0, 1);
  *l->mutable_radiance() = rgb(5, 5, 5);
  s.mutable_render()->set_samples_per_pixel(4);
  return s;
}

ImageBuffer render(const v1::Scene& s, const std::filesystem::path& root = ".") {
  PreparedFrame frame(s, root, 0);
  return renderFrame(frame, 16);
}

TEST(Bump, ZeroScaleLeavesTheImageBitIdentical) {
  for (auto integrator : {v1::INTEGRATOR_DISTRIBUTED, v1::INTEGRATOR_PATH}) {
    v1::Scene plain = orange(-1), flat = orange(0);
    plain.mutable_render()->set_integrator(integrator);
    flat.mutable_render()->set_integrator(integrator);
    ImageBuffer a = render(plain), b = render(flat);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)))
        << v1::Integrator_Name(integrator);
  }
}

TEST(Bump, NonZeroScaleChangesShadingButNotTheSilhouette) {
  ImageBuffer a = render(orange(-1)), b = render(orange(0.02));
  double diff = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      EXPECT_EQ(a.at(x, y, 3), b.at(x, y, 3)) << "alpha at " << x << "," << y;
      diff += std::fabs(a.at(x, y, 0) - b.at(x, y, 0));
    }
  EXPECT_GT(diff / (a.width * a.height), 1e-3);
}

TEST(Bump, ZeroScaleImageHeightMapLeavesTheImageBitIdentical) {
  TempDirectory dir;
  writeRgbImage(
      dir / "height.png", 32, 32,
      [](int x, int y, float* c) { c[0] = c[1] = c[2] = ((x / 4 + y / 4) % 2) ? 1.0f : 0.0f; },
      OIIO::TypeDesc::UINT8);
  v1::Scene plain = orange(-1), flat = orange(-1), bumped = orange(-1);
  flat.mutable_materials(0)->set_bump("height.png");
  flat.mutable_materials(0)->set_bump_scale(0);
  bumped.mutable_materials(0)->set_bump("height.png");
  bumped.mutable_materials(0)->set_bump_scale(0.01);
  ImageBuffer a = render(plain, dir.path()), b = render(flat, dir.path()),
              c = render(bumped, dir.path());
  EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)));
  EXPECT_NE(0, std::memcmp(a.pixels.data(), c.pixels.data(), a.pixels.size() * sizeof(float)));
}

// A mirror facing the camera with an opaque black wall between them and the sky behind the
// camera... the wall sits behind the camera, where the mirror's reflection looks.
v1::Scene mirrorScene(bool reflectionMapping, const std::string& map) {
  v1::Scene s;
  setCamera(s, vec(0, 0, -2), vec(0, 0, 0), 16, 16, 20);
  auto* chrome = s.add_materials();
  chrome->set_name("chrome");
  *chrome->mutable_specular() = rgb(0.9, 0.9, 0.9);
  chrome->set_mirror(true);
  addDiffuse(s, "black", 0.0);
  // The mirror: a quad at z = 0 facing -z (towards the camera).
  addQuad(s, "chrome", vec(1, -1, 0), vec(-2, 0, 0), vec(0, 2, 0));
  // A black wall behind the camera, facing +z: what a traced reflection sees.
  addQuad(s, "black", vec(-5, -5, -4), vec(10, 0, 0), vec(0, 10, 0));
  s.mutable_environment()->set_map(map);
  s.mutable_environment()->set_reflection_mapping(reflectionMapping);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_DISTRIBUTED);
  s.mutable_render()->set_samples_per_pixel(1);
  return s;
}

TEST(ReflectionMapping, MirrorDirectionsReadTheMapInsteadOfTracing) {
  TempDirectory dir;
  // Radiance 2 everywhere except a darker top half, so direction matters but is easy to check.
  writeRgbImage(
      dir / "sky.exr", 16, 8,
      [](int, int y, float* c) { c[0] = c[1] = c[2] = y < 4 ? 1.0f : 2.0f; },
      OIIO::TypeDesc::FLOAT);
  ImageBuffer traced = render(mirrorScene(false, "sky.exr"), dir.path());
  ImageBuffer mapped = render(mirrorScene(true, "sky.exr"), dir.path());
  PreparedFrame frame(mirrorScene(true, "sky.exr"), dir.path(), 0);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      // Traced: the mirror shows the black wall. Mapped: 0.9 x the map along the reflection.
      EXPECT_EQ(traced.at(x, y, 0), 0.0f) << x << "," << y;
      Ray r = frame.camera().generateRay(x + 0.5f, y + 0.5f, Vec2(0.5f, 0.5f), 0);
      Vec3 reflected(r.direction.x, r.direction.y, -r.direction.z);
      float expected = 0.9f * frame.background(reflected).x;
      EXPECT_NEAR(mapped.at(x, y, 0), expected, 0.08f) << x << "," << y;
      EXPECT_GE(mapped.at(x, y, 0), 0.9f - 1e-4f);
    }
}

}  // namespace
}  // namespace tessera
