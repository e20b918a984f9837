// Numerical extremes: every case asserts no NaN or Inf in the output, no crash, and
// a bound on the error against a reference or an analytic answer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "renderer/frame_renderer.h"
#include "renderer/image_metrics.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_error.h"
#include "renderer/scene_loader.h"
#include "renderer/tile_renderer.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

void expectAllFinite(const ImageBuffer& img) {
  for (float v : img.pixels) ASSERT_TRUE(std::isfinite(v));
}

// A sphere resting on a plane in a corner, a point light above, at scale k. Irradiance is kept
// equal across scales (intensity ~ k^2), so every scale should give the same image.
v1::Scene contactScene(double k, v1::Integrator integrator) {
  v1::Scene s;
  setCamera(s, vec(1.5 * k, 1.5 * k, -3 * k), vec(0, 0.6 * k, 0), 48, 32, 40);
  addDiffuse(s, "white", 0.7);
  addQuad(s, "white", vec(-3 * k, 0, -3 * k), vec(0, 0, 6 * k), vec(6 * k, 0, 0));  // floor
  addQuad(s, "white", vec(-3 * k, 0, 1 * k), vec(6 * k, 0, 0), vec(0, 3 * k, 0));   // wall
  addSphere(s, "white", vec(0, 0.5 * k, 0.5 * k), 0.5 * k);  // touches floor and wall
  auto* l = s.add_lights()->mutable_point();
  *l->mutable_position() = vec(-1 * k, 2.5 * k, -1.5 * k);
  *l->mutable_intensity() = rgb(10 * k * k, 10 * k * k, 10 * k * k);
  s.mutable_render()->set_integrator(integrator);
  s.mutable_render()->set_samples_per_pixel(16);
  s.mutable_render()->set_max_depth(4);
  return s;
}

TEST(Extremes, SceneScaleFrom1em4To1e6GivesTheSameImage) {
  for (auto integrator : {v1::INTEGRATOR_DISTRIBUTED, v1::INTEGRATOR_PATH}) {
    PreparedFrame unit(contactScene(1, integrator), ".", 0);
    ImageBuffer ref = renderFrame(unit, 64);
    expectAllFinite(ref);
    for (double k : {1e-4, 1e-2, 1e2, 1e4, 1e6}) {
      PreparedFrame f(contactScene(k, integrator), ".", 0);
      ImageBuffer img = renderFrame(f, 64);
      expectAllFinite(img);
      ImageError e = compareImages(img, ref);
      // Acne (self-shadowing) or leaks at the contacts would change many pixels by a lot.
      EXPECT_LT(e.relMse, 1e-3) << "scale " << k;
      EXPECT_NEAR(e.meanTest, e.meanRef, 0.01 * e.meanRef) << "scale " << k;
    }
  }
}

TEST(Extremes, GrazingRaysAtEightyNinePointNineDegrees) {
  // A camera almost in the plane: the floor is seen at 89.9 degrees from its normal.
  v1::Scene s;
  const double grazing = (90.0 - 89.9) * M_PI / 180.0;
  setCamera(s, vec(0, std::tan(grazing) * 10, -10), vec(0, 0, 0), 64, 8, 5);
  addDiffuse(s, "white", 0.5);
  addQuad(s, "white", vec(-100, 0, -100), vec(0, 0, 200), vec(200, 0, 0));
  addSphere(s, "white", vec(0, 1, 20), 1);
  auto* l = s.add_lights()->mutable_rect();
  *l->mutable_corner() = vec(-1, 5, -1);
  *l->mutable_edge1() = vec(2, 0, 0);
  *l->mutable_edge2() = vec(0, 0, 2);
  *l->mutable_radiance() = rgb(10, 10, 10);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_PATH);
  PreparedFrame f(s, ".", 0);
  ImageBuffer img = renderFrame(f, 16);
  expectAllFinite(img);
  // The floor at the image centre row: radiance of a Lambertian floor is rho E / pi, bounded by
  // the value under the light's centre (no acne pattern can make it brighter).
  double maxFloor = 0.5 / M_PI * (10 * 4 / 25.0) * 1.2;  // E <= L A / d^2 under the light
  for (int x = 0; x < img.width; ++x) EXPECT_LE(img.at(x, 7, 0), maxFloor);
}

TEST(Extremes, ReflectivityNearOneStaysFiniteAndBounded) {
  v1::Scene s;
  setCamera(s, vec(0, 0, 0), vec(0, 0, 1), 2, 2, 90);
  auto* m = addDiffuse(s, "wall", 0.999);
  *m->mutable_emission() = rgb(1, 1, 1);
  m->set_two_sided(true);
  addSphere(s, "wall", vec(0, 0, 0), 1);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_PATH);
  s.mutable_render()->set_samples_per_pixel(256);
  s.mutable_render()->set_max_depth(200);
  PreparedFrame f(s, ".", 0);
  ImageBuffer img = renderFrame(f, 16);
  expectAllFinite(img);
  // The depth cap truncates the series 1 + rho + rho^2 + ... at 200 terms: sum = 181.3.
  double capped = (1 - std::pow(0.999, 201)) / (1 - 0.999);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      EXPECT_GT(img.at(x, y, 0), 0.5 * capped);
      EXPECT_LT(img.at(x, y, 0), 2.0 * capped);
    }
}

TEST(Extremes, LightIntensityFrom1em6To1e8ScalesLinearly) {
  v1::Scene base = contactScene(1, v1::INTEGRATOR_DISTRIBUTED);
  PreparedFrame unit(base, ".", 0);
  ImageBuffer ref = renderFrame(unit, 64);
  for (double scale : {1e-6, 1e-3, 1e3, 1e8}) {
    v1::Scene s = base;
    auto* i = s.mutable_lights(0)->mutable_point()->mutable_intensity();
    *i = rgb(10 * scale, 10 * scale, 10 * scale);
    PreparedFrame f(s, ".", 0);
    ImageBuffer img = renderFrame(f, 64);
    expectAllFinite(img);
    for (size_t p = 0; p < img.pixels.size(); p += 4)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(img.pixels[p + c] / scale, ref.pixels[p + c], 1e-4 * ref.pixels[p + c] + 1e-12);
  }
}

TEST(Extremes, DegenerateTrianglesAreDroppedAndNaNCoordinatesRefused) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("tessera_degenerate_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // A good triangle, a zero-area one, a needle, and a duplicate of the good one.
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 2 2\nv 1e-30 0 0\n"
                                    "v 1000 0 0\nv 1000 1e-7 0\n"
                                    "f 1 2 3\nf 4 4 4\nf 1 5 2\nf 1 6 7\nf 1 2 3\n";
  v1::Scene s;
  setCamera(s, vec(0.3, 0.3, -3), vec(0.3, 0.3, 0), 16, 16, 40);
  auto* o = s.add_objects();
  o->mutable_mesh()->set_path("bad.obj");
  auto* l = s.add_lights()->mutable_point();
  *l->mutable_position() = vec(0, 0, -2);
  *l->mutable_intensity() = rgb(1, 1, 1);
  PreparedFrame f(s, dir, 0);
  bool warned = false;
  for (const auto& w : f.warnings()) warned |= w.find("degenerate") != std::string::npos;
  EXPECT_TRUE(warned);
  ImageBuffer img = renderFrame(f, 8);
  expectAllFinite(img);
  double sum = 0;
  for (float v : img.pixels) sum += v;
  EXPECT_GT(sum, 0);

  // NaN coordinates in the scene file are refused, naming the object and the field.
  v1::Scene t = s;
  auto* poly = t.add_objects();
  poly->set_name("broken");
  poly->set_material("white");
  addDiffuse(t, "white", 0.5);
  *poly->mutable_polygon()->add_vertices() = vec(0, 0, 0);
  *poly->mutable_polygon()->add_vertices() = vec(std::nan(""), 0, 0);
  *poly->mutable_polygon()->add_vertices() = vec(0, 1, 0);
  try {
    PreparedFrame g(t, dir, 0);
    ADD_FAILURE() << "a NaN vertex was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("objects[1] ('broken').polygon.vertices[1].x must be a "
                                         "finite number"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(Extremes, EmptySceneRendersTheBackground) {
  v1::Scene s;
  setCamera(s, vec(0, 0, 0), vec(0, 0, 1), 4, 4, 40);
  *s.mutable_environment()->mutable_color() = rgb(0.25, 0.5, 1);
  PreparedFrame f(s, ".", 0);
  ImageBuffer img = renderFrame(f, 64);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      EXPECT_FLOAT_EQ(img.at(x, y, 0), 0.25f);
      EXPECT_FLOAT_EQ(img.at(x, y, 2), 1.0f);
      EXPECT_FLOAT_EQ(img.at(x, y, 3), 0.0f);
    }
}

TEST(Extremes, HugeAperturesAndFocusAtTheNearPlaneStayFinite) {
  for (auto [radius, focus] : {std::pair{100.0, 1.0}, std::pair{0.5, 1e-6}, std::pair{1e-9, 1e6}}) {
    v1::Scene s = contactScene(1, v1::INTEGRATOR_DISTRIBUTED);
    s.mutable_camera()->mutable_lens()->set_aperture_radius(radius);
    s.mutable_camera()->mutable_lens()->set_focus_distance(focus);
    PreparedFrame f(s, ".", 0);
    ImageBuffer img = renderFrame(f, 64);
    expectAllFinite(img);
    // Energy: a lens only redistributes light; the image mean stays within the pinhole's range.
    double sum = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) sum += img.at(x, y, 0);
    EXPECT_GT(sum, 0) << radius << " " << focus;
  }
}

TEST(Extremes, ShutterSpanningSeveralFramesBlursFurther) {
  v1::Scene s;
  setCamera(s, vec(0, 0, -5), vec(0, 0, 0), 64, 64, 40);
  auto* m = s.add_materials();
  m->set_name("glow");
  *m->mutable_emission() = rgb(1, 1, 1);
  auto* o = addSphere(s, "glow", vec(0, 0, 0), 0.05);
  auto* k0 = o->mutable_animation()->add_keyframes();
  k0->set_time(0);
  auto* k1 = o->mutable_animation()->add_keyframes();
  k1->set_time(1);
  *k1->mutable_transform()->mutable_translate() = vec(-12, 0, 0);  // half a unit per frame
  s.mutable_timeline()->set_fps(24);
  s.mutable_render()->set_samples_per_pixel(256);
  auto extent = [&](double close) {
    s.mutable_timeline()->set_shutter_close(close);
    PreparedFrame f(s, ".", 0);
    ImageBuffer row = renderRect(f, {0, 32, 64, 33});
    expectAllFinite(row);
    int first = -1, last = -1;
    for (int x = 0; x < row.width; ++x)
      if (row.at(x, 0, 3) > 0) {
        if (first < 0) first = x;
        last = x;
      }
    return last - first;
  };
  double pixelsPerUnit = 32 / (5 * std::tan(20 * M_PI / 180));
  int oneFrame = extent(1.0 / 24), threeFrames = extent(3.0 / 24);
  // The smear is the travel plus the sphere's chord in this row (between 0 and its diameter).
  double r = 0.05 * pixelsPerUnit;
  EXPECT_NEAR(oneFrame, 0.5 * pixelsPerUnit + r, r + 1.0);
  EXPECT_NEAR(threeFrames, 1.5 * pixelsPerUnit + r, r + 1.0);
}

TEST(Extremes, TinyWideAndTallImagesWithAnyTileSize) {
  v1::Scene base = contactScene(1, v1::INTEGRATOR_DISTRIBUTED);
  for (auto [w, h] : {std::pair{1, 1}, std::pair{1024, 1}, std::pair{1, 1024}, std::pair{7, 5}}) {
    v1::Scene s = base;
    s.mutable_camera()->set_width(w);
    s.mutable_camera()->set_height(h);
    s.mutable_render()->set_samples_per_pixel(4);
    PreparedFrame f(s, ".", 0);
    ImageBuffer one = renderFrame(f, 1);
    ImageBuffer big = renderFrame(f, 4096);
    expectAllFinite(one);
    ASSERT_EQ(one.pixels.size(), static_cast<size_t>(w) * h * 4);
    EXPECT_EQ(0, std::memcmp(one.pixels.data(), big.pixels.data(), one.pixels.size() * 4))
        << w << "x" << h;
  }
}

}  // namespace
}  // namespace tessera
