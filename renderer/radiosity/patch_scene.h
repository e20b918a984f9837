#pragma once
// The patches of a PatchMesh in an Embree BVH, for the two queries form factors need: which
// patch a ray sees first (hemicube pixels) and whether a segment is blocked (ray-cast
// visibility). Counts every ray, for the benchmarks' rays per second.
#include <Imath/ImathVec.h>

#include <atomic>
#include <cstdint>
#include <string>

#include "renderer/radiosity/patch_mesh.h"
#include "renderer/util/embree_device.h"

namespace tessera::radiosity {

class PatchScene {
 public:
  // What a ray sees: a receiving patch, nothing, or the back of a one-sided patch (absorbed).
  static constexpr int kMiss = -1;
  static constexpr int kBackOfOneSided = -2;

  // Keeps a reference to `mesh`, which must outlive this object.
  explicit PatchScene(const PatchMesh& mesh);
  ~PatchScene();
  PatchScene(const PatchScene&) = delete;
  PatchScene& operator=(const PatchScene&) = delete;

  // The patch hit first along origin + t dir for t in (tNear, inf), or kMiss/kBackOfOneSided.
  int firstHit(const Imath::V3f& origin, const Imath::V3f& dir, float tNear) const;
  // firstHit for up to 16 rays from one origin as one Embree packet (coherent hemicube rays trace
  // faster together); seen[k] for k < count. Same answers as firstHit, ray for ray.
  static constexpr int kPacket = 16;
  void firstHits(const Imath::V3f& origin, const Imath::V3f* dirs, int count, float tNear,
                 int* seen) const;
  // Whether anything lies on origin + t dir for t in (tNear, tFar).
  bool occluded(const Imath::V3f& origin, const Imath::V3f& dir, float tNear, float tFar) const;

  const PatchMesh& mesh() const { return mesh_; }
  uint64_t raysTraced() const { return rays_.load(std::memory_order_relaxed); }

 private:
  int sideOf(unsigned primitive, const Imath::V3f& dir) const;
  const PatchMesh& mesh_;
  EmbreeDevice device_;  // declared first: released after the scene
  RTCScene scene_ = nullptr;
  mutable std::atomic<uint64_t> rays_{0};
};

}  // namespace tessera::radiosity
