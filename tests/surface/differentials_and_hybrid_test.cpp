// Footprints that follow rays through a mirror, and the hybrid integrator's diffuse indirect
// term taking the texture's albedo at the pixel (not the radiosity patch's mean).
#include "renderer/prepared_frame.h"
// (the proto-including header first; see surface_scenes.h)

#include <gtest/gtest.h>

#include "renderer/frame_renderer.h"
#include "renderer/radiosity_view.h"
#include "tests/surface/surface_scenes.h"

namespace tessera {
namespace {
using namespace tessera::testing;
using namespace tessera::surface_testing;

v1::Material* addChecker(v1::Scene& s, const std::string& name) {
  auto* m = s.add_materials();
  m->set_name(name);
  *m->mutable_diffuse() = rgb(0.8, 0.8, 0.8);
  m->mutable_mapping()->set_kind(v1::TextureMapping::MAPPING_PLANAR);
  *m->mutable_mapping()->mutable_axis() = vec(0, 1, 0);
  *m->mutable_mapping()->mutable_reference() = vec(1, 0, 0);
  auto* p = m->mutable_procedural();
  p->set_kind(v1::ProceduralTexture::PROCEDURAL_CHECKER_2D);
  *p->mutable_color_a() = rgb(0.8, 0.8, 0.8);
  *p->mutable_color_b() = rgb(0.1, 0.1, 0.1);
  p->set_frequency(2);
  return m;
}

TEST(RayDifferentials, CheckerSeenInAMirrorStillConvergesToGreyAtTheHorizon) {
  // The camera looks along +x at a vertical mirror; the mirror shows the checker floor
  // receding to the horizon behind the camera. A point light far overhead gives the floor an
  // almost uniform irradiance E = I / h^2, so its radiance is albedo * E / pi.
  v1::Scene s;
  setCamera(s, vec(0, 1, 0), vec(10, 0.7, 0), 64, 64, 40);
  addChecker(s, "checker");
  auto* chrome = s.add_materials();
  chrome->set_name("chrome");
  *chrome->mutable_specular() = rgb(1, 1, 1);
  chrome->set_mirror(true);
  addQuad(s, "checker", vec(-2000, 0, -2000), vec(0, 0, 4000), vec(2005, 0, 0));
  addQuad(s, "chrome", vec(5, 0, -50), vec(0, 0, 100), vec(0, 50, 0));
  const double h = 1e4;
  auto* light = s.add_lights()->mutable_point();
  *light->mutable_position() = vec(0, h, 0);
  *light->mutable_intensity() = rgb(M_PI * h * h, M_PI * h * h, M_PI * h * h);
  s.mutable_render()->set_integrator(v1::INTEGRATOR_DISTRIBUTED);
  s.mutable_render()->set_samples_per_pixel(16);
  PreparedFrame frame(s, ".", 0);
  ImageBuffer img = renderFrame(frame, 16);
  // Above the mirrored horizon the mirror shows the black sky.
  int horizon = 0;
  while (horizon < img.height && regionStats(img, 0, 0, horizon, 64, horizon + 1).mean < 0.05)
    ++horizon;
  ASSERT_GT(horizon, 10);
  ASSERT_LT(horizon, 40);
  const double grey = 0.5 * (0.8 + 0.1);
  RegionStats far = regionStats(img, 0, 0, horizon + 1, 64, horizon + 5);
  EXPECT_NEAR(far.mean, grey, 0.02 * grey);
  EXPECT_LT(far.stddev, 0.03 * grey) << "the mirrored far floor aliases";
}

// Incident indirect irradiance pi everywhere: the hybrid term is then exactly the albedo.
class UniformIrradiance : public RadiositySolutionView {
 public:
  Color radiance(const SurfaceHit&) const override { return Color(0, 0, 0); }
  Color indirectIrradiance(const SurfaceHit&) const override { return Color(kPi, kPi, kPi); }
};

TEST(Hybrid, DiffuseIndirectTermUsesTheTexturedAlbedoAtThePixel) {
  v1::Scene s;
  setCamera(s, vec(0, 3, 0), vec(0, 0, 0.001), 32, 32, 40);
  addChecker(s, "checker");
  addQuad(s, "checker", vec(-5, 0, -5), vec(0, 0, 10), vec(10, 0, 0));
  s.mutable_render()->set_integrator(v1::INTEGRATOR_HYBRID);
  s.mutable_render()->set_samples_per_pixel(1);
  s.mutable_render()->mutable_output()->add_channels("albedo");
  PreparedFrame frame(s, ".", 0, std::make_shared<UniformIrradiance>());
  ImageBuffer img = renderFrame(frame, 16);
  const int iAlbedo = img.channelIndex("albedo.R");
  int light = 0, dark = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      // No lights: the pixel is the indirect term alone, albedo * E / pi = albedo.
      EXPECT_NEAR(img.at(x, y, 0), img.at(x, y, iAlbedo), 1e-5f) << x << "," << y;
      if (img.at(x, y, 0) > 0.75f) ++light;
      if (img.at(x, y, 0) < 0.15f) ++dark;
    }
  // Both checker colours appear (not the mean albedo 0.45 a patch would carry).
  EXPECT_GT(light, 100);
  EXPECT_GT(dark, 100);
}

}  // namespace
}  // namespace tessera
