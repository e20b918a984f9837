// Camera rays traced as Embree packets: on triangle meshes the packet kernels give each ray the
// bits that the single-ray kernel gives it, whatever the packet's width, fill and neighbours.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "renderer/embree_scene.h"
#include "renderer/integrator.h"
#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"
#include "renderer/tile_renderer.h"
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

TEST(RayPacket, ScenesWithSpheresKeepSingleRays) {
  // Embree's packet kernel for points rounds a sphere's t differently from its single-ray
  // kernel (here 1-2 ulps on about 1% of the hits; on CPUs without AVX-512 rtcIntersect16 may
  // fall back to single rays and agree), so a scene with spheres or disks is not traced in
  // packets. The count is recorded, not asserted: it is Embree's and the CPU's.
  const std::string spheres = "scenes/spheres-point-lights.txtpb";
  const v1::Scene s = sceneFile(spheres, 48, 32);
  const std::string root = std::string(TESSERA_SOURCE_DIR) + "/scenes";
  EXPECT_FALSE(PreparedFrame(s, root, 0).embree().packetsMatchSingleRays());
  EXPECT_TRUE(
      PreparedFrame(sceneFile(kCornell, 8, 8), kCornellRoot, 0).embree().packetsMatchSingleRays());
  const Comparison c = comparePacketsWithSingleRays(s, root, false);
  ::testing::Test::RecordProperty("sphere_hits_differing", static_cast<int>(c.mismatches));
  ::testing::Test::RecordProperty("sphere_hits_compared", static_cast<int>(c.compared));
}

// A pixel's mean radiance over samples [begin, end) as renderPixel made it before packets: one
// camera ray at a time, each traced by itself (frame.intersect inside estimateRadiance). With
// `adaptive`, `end` is only the first target: as renderPixel did, each time the samples reach the
// target and the luminance's relative standard error is above the threshold, the target grows
// by a set, up to the adaptive maximum.
Color singleRayPixel(const PreparedFrame& frame, int x, int y, uint32_t begin, uint32_t end,
                     bool adaptive = false) {
  const EffectiveSettings& s = frame.settings();
  uint32_t grid = std::min<uint32_t>(
      s.pixelGrid, static_cast<uint32_t>(std::sqrt(static_cast<double>(s.samplesPerPixel))));
  PixelSampler sampler(s.seed, frame.frame(), x, y, std::max<uint32_t>(grid, 1));
  const Camera& camera = frame.camera();
  const bool time = frame.plan().movingObjects > 0 || camera.moves();
  double sum[3] = {0, 0, 0}, sumSq[3] = {0, 0, 0};
  uint32_t target = end, count = 0;
  for (uint32_t j = begin; j < target; ++j) {
    sampler.startSample(j);
    const Vec2 pos = sampler.pixelPosition();
    const Vec2 lensSample = camera.hasLens() ? sampler.next2D() : Vec2(0.5f, 0.5f);
    const float timeSample = time ? sampler.next1D() : 0.0f;
    const Ray ray = camera.generateRay(x + pos.x, y + pos.y, lensSample, timeSample);
    PrimaryInfo primary;
    const Color L = estimateRadiance(frame, ray, sampler, nullptr, &primary);
    for (int c = 0; c < 3; ++c) {
      sum[c] += L[c];
      sumSq[c] += static_cast<double>(L[c]) * L[c];
    }
    ++count;
    if (adaptive && j + 1 == target && target < s.adaptiveMaxSamples && count > 1) {
      double mean = 0, var = 0;
      const double w[3] = {0.2126, 0.7152, 0.0722};
      for (int c = 0; c < 3; ++c) {
        const double m = sum[c] / count;
        mean += w[c] * m;
        var += w[c] * std::max(0.0, sumSq[c] / count - m * m);
      }
      if (std::sqrt(var / count) / std::max(mean, 1e-3) > s.adaptiveThreshold)
        target = std::min(s.adaptiveMaxSamples, target + sampler.samplesPerSet());
    }
  }
  const double n = count;
  return Color(static_cast<float>(sum[0] / n), static_cast<float>(sum[1] / n),
               static_cast<float>(sum[2] / n));
}

// renderRect (camera rays in packets) against the single-ray loop above, pixel for pixel and
// bit for bit: the path tracer on the box with a lens, a moving camera and a moving mesh.
void expectPacketRenderIsTheSingleRayRender(uint32_t spp, std::optional<SampleRange> range,
                                            double adaptiveThreshold = 0) {
  v1::Scene s = cornellInMotion(12, 8);
  s.mutable_render()->set_samples_per_pixel(spp);
  s.mutable_render()->set_max_depth(4);
  s.mutable_render()->set_adaptive_threshold(adaptiveThreshold);
  if (adaptiveThreshold > 0) s.mutable_render()->set_adaptive_max_samples(4 * spp);
  const auto frame = prepareFrame(s, kCornellRoot, 0);
  ASSERT_TRUE(frame->embree().packetsMatchSingleRays());
  ASSERT_TRUE(frame->camera().hasLens() && frame->camera().moves());
  const ImageBuffer image = renderRect(*frame, PixelRect{0, 0, 12, 8}, nullptr, nullptr, range);
  const uint32_t begin = range ? range->begin : 0, end = range ? range->end : spp;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 12; ++x) {
      const Color expected = singleRayPixel(*frame, x, y, begin, end, adaptiveThreshold > 0);
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(image.at(x, y, c), expected[c]) << "pixel " << x << "," << y << " channel " << c;
    }
}

TEST(RayPacket, RenderIsTheSingleRayRenderWithFullPackets) {
  expectPacketRenderIsTheSingleRayRender(32, std::nullopt);
}

TEST(RayPacket, RenderIsTheSingleRayRenderWithAPartialLastPacket) {
  // 16 + 5 samples: a packet of 8 lanes with 5 valid.
  expectPacketRenderIsTheSingleRayRender(21, std::nullopt);
}

TEST(RayPacket, SamplePassIsTheSingleRayRenderOfItsSamples) {
  // A pass that starts inside what would be a whole render's first packet: [3, 22) is traced as
  // packets of 16 and 3.
  expectPacketRenderIsTheSingleRayRender(32, SampleRange{3, 22});
}

TEST(RayPacket, AdaptiveSamplingDecidesOnlyWhereTheSamplesReachTheTarget) {
  // 64 samples in packets of 16: the noise is judged at 64 (and at each grown target), as with
  // one ray at a time, not after every packet.
  expectPacketRenderIsTheSingleRayRender(64, std::nullopt, 0.05);
}

}  // namespace
}  // namespace tessera
