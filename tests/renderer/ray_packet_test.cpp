// Camera rays traced as Embree packets: on triangle meshes the packet kernels give each ray the
// bits that the single-ray kernel gives it, whatever the packet's width, fill and neighbours.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "renderer/embree_scene.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"
#include "tests/support/scene_builders.h"

namespace tessera {
namespace {
using namespace tessera::testing;

v1::Scene sceneFile(const std::string& relative, int width, int height) {
  v1::Scene s = loadSceneFile(std::string(TESSERA_SOURCE_DIR) + "/" + relative);
  s.mutable_camera()->set_width(width);
  s.mutable_camera()->set_height(height);
  return s;
}

const std::string kCornell = "scenes/cornell-box/cornell_box.txtpb";
const std::string kCornellRoot = std::string(TESSERA_SOURCE_DIR) + "/scenes/cornell-box";

// The Cornell box with everything that moves or blurs a camera ray: a thin lens, a camera that
// moves over the shutter and a quad (a triangle mesh: a motion instance) crossing the view.
v1::Scene cornellInMotion(int width, int height) {
  v1::Scene s = sceneFile(kCornell, width, height);
  v1::Camera& c = *s.mutable_camera();
  c.mutable_lens()->set_aperture_radius(12);
  c.mutable_lens()->set_focus_distance(900);
  for (double t : {0.0, 0.02}) {
    v1::CameraKey* k = c.add_keys();
    k->set_time(t);
    *k->mutable_position() = vec(278 + 2000 * t, 273, -800);
    *k->mutable_look_at() = vec(278, 273, 0);
  }
  s.add_materials()->set_name("pane");
  *s.mutable_materials(s.materials_size() - 1)->mutable_diffuse() = rgb(0.5, 0.5, 0.5);
  v1::Object* pane = addQuad(s, "pane", vec(150, 150, 100), vec(120, 0, 0), vec(0, 120, 20));
  for (double t : {0.0, 0.02}) {
    v1::Keyframe* k = pane->mutable_animation()->add_keyframes();
    k->set_time(t);
    *k->mutable_transform()->mutable_translate() = vec(4000 * t, 1000 * t, 0);
  }
  s.mutable_timeline()->set_shutter_open(0);
  s.mutable_timeline()->set_shutter_close(0.02);
  return s;
}

bool sameBits(const std::optional<EmbreeHit>& a, const std::optional<EmbreeHit>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  return a->object == b->object && a->primitive == b->primitive &&
         std::memcmp(&a->t, &b->t, sizeof(float)) == 0 &&
         std::memcmp(&a->u, &b->u, sizeof(float)) == 0 &&
         std::memcmp(&a->v, &b->v, sizeof(float)) == 0;
}

struct Comparison {
  size_t compared = 0, hits = 0, moving = 0, mismatches = 0;
};

// Every pixel's 16 camera rays (jittered, with lens and time samples), traced as packets of
// every size from 1 to 16 and compared with rtcIntersect1's hits. `scatter`: directions drawn
// at random instead, lanes that part at the first node.
Comparison comparePacketsWithSingleRays(const v1::Scene& s, const std::string& root, bool scatter) {
  PreparedFrame frame(s, root, 0);
  const EmbreeScene& embree = frame.embree();
  const int width = frame.camera().width(), height = frame.camera().height();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  Comparison result;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      EmbreeRay rays[kMaxPacketRays];
      std::optional<EmbreeHit> single[kMaxPacketRays];
      for (size_t k = 0; k < kMaxPacketRays; ++k) {
        Ray r = frame.camera().generateRay(x + u01(rng), y + u01(rng), Vec2(u01(rng), u01(rng)),
                                           u01(rng));
        if (scatter)
          r.direction =
              normalizedSafe(Vec3(u01(rng) - 0.5f, u01(rng) - 0.5f, u01(rng)), Vec3(0, 0, 1));
        rays[k] = EmbreeRay{r.origin, r.direction, std::numeric_limits<float>::infinity(), r.time};
        single[k] = embree.intersect(r.origin, r.direction, rays[k].tMax, r.time);
        result.hits += single[k].has_value();
        result.moving += single[k] && frame.objects()[single[k]->object].moving;
      }
      for (size_t count = 1; count <= kMaxPacketRays; ++count) {
        std::optional<EmbreeHit> packet[kMaxPacketRays];
        embree.intersectCoherent(std::span(rays, count), std::span(packet, count));
        for (size_t k = 0; k < count; ++k) {
          ++result.compared;
          result.mismatches += !sameBits(packet[k], single[k]);
        }
      }
    }
  return result;
}

TEST(RayPacket, CornellBoxHitsMatchSingleRaysBitForBit) {
  const Comparison c =
      comparePacketsWithSingleRays(sceneFile(kCornell, 48, 32), kCornellRoot, false);
  EXPECT_GT(c.hits, c.compared / 16 / 2);
  EXPECT_EQ(c.mismatches, 0u) << "of " << c.compared;
}

TEST(RayPacket, LensCameraMotionAndMovingMeshHitsMatchSingleRaysBitForBit) {
  const Comparison c = comparePacketsWithSingleRays(cornellInMotion(48, 32), kCornellRoot, false);
  EXPECT_GT(c.moving, 100u);  // the moving pane is in view
  EXPECT_EQ(c.mismatches, 0u) << "of " << c.compared;
}

TEST(RayPacket, ScatteredRaysHitsMatchSingleRaysBitForBit) {
  // Lanes that leave the packet's common path early (Embree then traces them one by one).
  const Comparison c = comparePacketsWithSingleRays(cornellInMotion(24, 16), kCornellRoot, true);
  EXPECT_GT(c.hits, 0u);
  EXPECT_EQ(c.mismatches, 0u) << "of " << c.compared;
}

TEST(RayPacket, SphereHitsDifferFromSingleRaysInTheLastBits) {
  // Why scenes with spheres or disks keep single rays: Embree's packet kernel for points
  // rounds t differently (1-2 ulps on about 1% of the hits here).
  const Comparison c =
      comparePacketsWithSingleRays(sceneFile("scenes/spheres-point-lights.txtpb", 48, 32),
                                   std::string(TESSERA_SOURCE_DIR) + "/scenes", false);
  printf("spheres: %zu of %zu\n", c.mismatches, c.compared);
  EXPECT_GT(c.mismatches, 0u);
}

}  // namespace
}  // namespace tessera
