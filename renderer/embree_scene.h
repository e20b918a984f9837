#pragma once
// The frame's Embree device and scene: static objects attached directly, each moving object as
// an instance of its own scene with one transform per motion step. Embree's headers stay out of
// this header (its callers see only hits and occlusion answers).
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "renderer/util/math.h"

struct RTCSceneTy;  // Embree's RTCScene handle

namespace tessera {

struct SceneObject;
class EmbreeDevice;

struct EmbreeHit {
  unsigned object = 0;     // index into the objects the scene was built from
  unsigned primitive = 0;  // triangle index (0 for spheres and disks)
  float u = 0, v = 0;      // Embree's barycentric coordinates on a triangle
  float t = 0;             // ray distance
};

// One ray of a packet query: origin + t direction for t in [0, tMax], at shutter time `time`.
struct EmbreeRay {
  Vec3 origin;
  Vec3 direction;
  float tMax = 0;
  float time = 0;
};

// The most rays one packet query traces together (Embree's widest packet).
inline constexpr size_t kMaxPacketRays = 16;

class EmbreeScene {
 public:
  // Throws SceneError with Embree's message when the device or the scene cannot be built.
  explicit EmbreeScene(const std::vector<SceneObject>& objects);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // The nearest hit along origin + t dir, t in [0, tMax], at shutter time `time` in [0, 1].
  std::optional<EmbreeHit> intersect(const Vec3& origin, const Vec3& dir, float tMax,
                                     float time) const;
  // The nearest hits of up to kMaxPacketRays rays traced together, as one Embree packet of the
  // smallest width (4, 8 or 16) that holds them, the lanes past the last ray masked off, with
  // the coherent flag: rays that start together and point alike (a pixel's camera rays) share
  // one traversal. hits[i] is ray i's hit.
  void intersectCoherent(std::span<const EmbreeRay> rays,
                         std::span<std::optional<EmbreeHit>> hits) const;
  // True when intersectCoherent gives every ray the bits intersect() gives it: the scene holds
  // triangle meshes only, static or moving (tests/renderer/ray_packet_test.cpp checks it).
  // Embree's packet kernel for spheres and disks rounds t differently in the last bits.
  bool packetsMatchSingleRays() const { return packetsMatchSingleRays_; }
  // True when something lies along origin + t dir for t in [0, tMax].
  bool occluded(const Vec3& origin, const Vec3& dir, float tMax, float time) const;

  // The Embree scene itself, for benchmarks that compare against bare Embree calls.
  RTCSceneTy* handle() const { return scene_; }

 private:
  void releaseScenes();
  std::unique_ptr<EmbreeDevice> device_;  // declared first: released after the scenes
  RTCSceneTy* scene_ = nullptr;
  std::vector<RTCSceneTy*> instanceScenes_;
  bool packetsMatchSingleRays_ = true;
};

}  // namespace tessera
