// Spheres take part in the radiosity solve: meshed into patches, they receive and reflect diffuse
// interreflection. In a furnace (a closed box whose walls and sphere all emit E and reflect
// rho) every surface reaches B = E / (1 - rho); a sphere left out of the solve shows E only.
#include <gtest/gtest.h>

#include "renderer/frame_renderer.h"
#include "renderer/prepared_frame.h"
#include "renderer/radiosity_bridge.h"
#include "renderer/render_plan.h"
#include "renderer/scene_loader.h"

namespace tessera {
namespace {

constexpr float kRho = 0.5f;
constexpr float kRadiance = 1.0f;  // L of the emission; E = pi L

v1::Scene furnaceWithSphere(v1::Integrator integrator) {
  v1::Scene scene = loadSceneFile(std::string(TESSERA_SOURCE_DIR) + "/scenes/radiosity-cube.txtpb");
  scene.clear_materials();
  auto* furnace = scene.add_materials();
  furnace->set_name("furnace");
  for (auto* c : {furnace->mutable_diffuse(), furnace->mutable_emission()}) {
    const float v = c == furnace->mutable_diffuse() ? kRho : kRadiance;
    c->set_r(v);
    c->set_g(v);
    c->set_b(v);
  }
  for (auto& object : *scene.mutable_objects()) object.set_material("furnace");
  auto* ball = scene.add_objects();
  ball->set_name("ball");
  ball->set_material("furnace");
  ball->mutable_sphere()->mutable_center()->set_x(0.5);
  ball->mutable_sphere()->mutable_center()->set_y(0.5);
  ball->mutable_sphere()->mutable_center()->set_z(0.5);
  ball->mutable_sphere()->set_radius(0.2);
  auto* camera = scene.mutable_camera();
  camera->mutable_look_at()->set_y(0.5);
  camera->mutable_look_at()->set_z(0.5);
  camera->set_fov_degrees(8);  // every pixel on the ball
  camera->set_width(4);
  camera->set_height(4);
  auto* render = scene.mutable_render();
  render->set_integrator(integrator);
  render->set_samples_per_pixel(1);
  auto* radiosity = render->mutable_radiosity();
  radiosity->set_patch_size(0.5);
  radiosity->set_hemicube_resolution(64);
  radiosity->set_shooting_threshold(1e-4);
  return scene;
}

TEST(SphereRadiosity, ASphereInAFurnaceReachesTheAnalyticRadiosity) {
  const v1::Scene scene = furnaceWithSphere(v1::INTEGRATOR_RADIOSITY);
  const auto build = buildFrame(scene, std::string(TESSERA_SOURCE_DIR) + "/scenes", 0);
  const RadiosityInput input = radiosityInput(*build);
  ASSERT_EQ(input.surfaces.size(), 7u) << "six walls and the ball";
  ASSERT_GT(input.surfaces.back().triangles.size(), 100u);
  const auto frame = prepareFrame(scene, std::string(TESSERA_SOURCE_DIR) + "/scenes", 0);
  ASSERT_NE(frame->radiosity(), nullptr);
  const ImageBuffer image = renderFrame(*frame, 4);
  // The `radiosity` integrator shows B / pi = L / (1 - rho) on the ball (L alone when the ball
  // is not in the solution).
  const float expected = kRadiance / (1 - kRho);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (size_t c = 0; c < 3; ++c)
        EXPECT_NEAR(image.at(x, y, c), expected, 0.03f * expected) << x << "," << y;
}

// The hybrid adds the ball's indirect light: traced direct light alone gives the ball
// L (emission) + rho L (one bounce of the walls' emission); radiosity adds the rest of the series,
// up to L / (1 - rho).
TEST(SphereRadiosity, TheHybridLightsTheBallWithTheInterreflection) {
  const v1::Scene scene = furnaceWithSphere(v1::INTEGRATOR_HYBRID);
  const auto frame = prepareFrame(scene, std::string(TESSERA_SOURCE_DIR) + "/scenes", 0);
  ASSERT_NE(frame->radiosity(), nullptr);
  v1::Scene distributed = scene;
  distributed.mutable_render()->set_integrator(v1::INTEGRATOR_DISTRIBUTED);
  distributed.mutable_render()->set_samples_per_pixel(64);
  v1::Scene hybrid = scene;
  hybrid.mutable_render()->set_samples_per_pixel(64);
  const std::string root = std::string(TESSERA_SOURCE_DIR) + "/scenes";
  const ImageBuffer traced = renderFrame(*prepareFrame(distributed, root, 0), 4);
  const ImageBuffer both = renderFrame(*prepareFrame(hybrid, root, 0), 4);
  double tracedMean = 0, bothMean = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      tracedMean += traced.at(x, y, 1) / 16.0;
      bothMean += both.at(x, y, 1) / 16.0;
    }
  const double expected = kRadiance / (1 - kRho);
  EXPECT_LT(tracedMean, 0.85 * expected) << "direct light alone should miss the interreflection";
  EXPECT_NEAR(bothMean, expected, 0.05 * expected);
}

}  // namespace
}  // namespace tessera
