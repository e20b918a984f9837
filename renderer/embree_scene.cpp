#include "renderer/embree_scene.h"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "renderer/scene_error.h"
#include "renderer/scene_geometry.h"
#include "renderer/util/embree_device.h"
#include "renderer/util/embree_ray.h"

namespace tessera {
namespace {

// The device's first error, if any, as a SceneError naming the step.
void throwOnEmbreeError(EmbreeDevice& device, const char* what) {
  const std::string error = device.takeError();
  if (!error.empty()) throw SceneError(fmt::format("{} failed: {}", what, error));
}

}  // namespace

EmbreeScene::EmbreeScene(const std::vector<SceneObject>& objects)
    : device_(std::make_unique<EmbreeDevice>()) {
  if (!*device_) throw SceneError("cannot create the Embree device");
  scene_ = rtcNewScene(device_->get());
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  for (size_t i = 0; i < objects.size(); ++i) {
    const SceneObject& rec = objects[i];
    RTCGeometry g = nullptr;
    if (rec.kind == SceneObject::Kind::kMesh) {
      if (rec.mesh.indices.empty()) continue;
      g = rtcNewGeometry(device_->get(), RTC_GEOMETRY_TYPE_TRIANGLE);
      float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                              RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                              rec.mesh.positions.size()));
      for (size_t k = 0; k < rec.mesh.positions.size(); ++k) {
        vb[3 * k] = rec.mesh.positions[k].x;
        vb[3 * k + 1] = rec.mesh.positions[k].y;
        vb[3 * k + 2] = rec.mesh.positions[k].z;
      }
      uint32_t* ib = static_cast<uint32_t*>(
          rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                  3 * sizeof(uint32_t), rec.mesh.indices.size() / 3));
      std::copy(rec.mesh.indices.begin(), rec.mesh.indices.end(), ib);
    } else {
      packetsMatchSingleRays_ = false;
      bool disk = rec.kind == SceneObject::Kind::kDisk;
      g = rtcNewGeometry(device_->get(), disk ? RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT
                                              : RTC_GEOMETRY_TYPE_SPHERE_POINT);
      float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
      vb[0] = rec.centre.x;
      vb[1] = rec.centre.y;
      vb[2] = rec.centre.z;
      vb[3] = rec.radius;
      if (disk) {
        float* nb = static_cast<float*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 1));
        nb[0] = rec.normal.x;
        nb[1] = rec.normal.y;
        nb[2] = rec.normal.z;
      }
    }
    rtcCommitGeometry(g);
    if (!rec.moving) {
      rtcAttachGeometryByID(scene_, g, static_cast<unsigned>(i));
      rtcReleaseGeometry(g);
      continue;
    }
    // A moving object: its own scene, instanced with one transform per time step.
    RTCScene inner = rtcNewScene(device_->get());
    rtcSetSceneFlags(inner, RTC_SCENE_FLAG_ROBUST);
    rtcAttachGeometry(inner, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(inner);
    instanceScenes_.push_back(inner);
    RTCGeometry inst = rtcNewGeometry(device_->get(), RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, inner);
    rtcSetGeometryTimeStepCount(inst, static_cast<unsigned>(rec.steps.size()));
    for (size_t s = 0; s < rec.steps.size(); ++s) {
      // Imath row-vector matrices are, read in memory order, column-major for column vectors.
      float xfm[16];
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) xfm[4 * r + c] = rec.steps[s][r][c];
      rtcSetGeometryTransform(inst, static_cast<unsigned>(s), RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR,
                              xfm);
    }
    rtcCommitGeometry(inst);
    rtcAttachGeometryByID(scene_, inst, static_cast<unsigned>(i));
    rtcReleaseGeometry(inst);
  }
  rtcCommitScene(scene_);
  try {
    throwOnEmbreeError(*device_, "building the Embree scene");
  } catch (...) {
    releaseScenes();  // the destructor does not run for a constructor that throws
    throw;
  }
}

EmbreeScene::~EmbreeScene() {
  releaseScenes();
}

void EmbreeScene::releaseScenes() {
  if (scene_) rtcReleaseScene(scene_);
  scene_ = nullptr;
  for (RTCScene s : instanceScenes_) rtcReleaseScene(s);
  instanceScenes_.clear();
}

std::optional<EmbreeHit> EmbreeScene::intersect(const Vec3& origin, const Vec3& dir, float tMax,
                                                float time) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = makeEmbreeRayHit(origin, dir, tMax, time);
  rtcIntersect1(scene_, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  EmbreeHit hit;
  hit.object = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
  hit.primitive = rh.hit.primID;
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
  hit.t = rh.ray.tfar;
  return hit;
}

namespace {

void tracePacket(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRayHit4* p) {
  rtcIntersect4(valid, scene, ctx, p);
}
void tracePacket(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRayHit8* p) {
  rtcIntersect8(valid, scene, ctx, p);
}
void tracePacket(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRayHit16* p) {
  rtcIntersect16(valid, scene, ctx, p);
}

// One packet of width N (RTCRayHit4, 8 or 16) holding rays[0, count), count <= N.
template <size_t N, typename RayHitN>
void intersectPacket(RTCScene scene, std::span<const EmbreeRay> rays,
                     std::span<std::optional<EmbreeHit>> hits) {
  // Inactive lanes are neither read nor written by Embree: only the valid mask is set for them.
  alignas(64) int valid[N];
  RayHitN packet;
  for (size_t i = 0; i < N; ++i) {
    if (i >= rays.size()) {
      valid[i] = 0;
      continue;
    }
    const EmbreeRay& r = rays[i];
    valid[i] = -1;
    setEmbreePacketLane(packet, i, r.origin, r.direction, r.tMax, r.time);
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  tracePacket(valid, scene, &ctx, &packet);
  for (size_t i = 0; i < rays.size(); ++i) {
    if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
      hits[i].reset();
      continue;
    }
    EmbreeHit& hit = hits[i].emplace();
    const unsigned inst = packet.hit.instID[0][i];
    hit.object = inst != RTC_INVALID_GEOMETRY_ID ? inst : packet.hit.geomID[i];
    hit.primitive = packet.hit.primID[i];
    hit.u = packet.hit.u[i];
    hit.v = packet.hit.v[i];
    hit.t = packet.ray.tfar[i];
  }
}

}  // namespace

void EmbreeScene::intersectCoherent(std::span<const EmbreeRay> rays,
                                    std::span<std::optional<EmbreeHit>> hits) const {
  if (rays.size() > kMaxPacketRays || hits.size() < rays.size())
    throw std::invalid_argument(
        fmt::format("intersectCoherent: {} rays for {} hits (at most {} rays)", rays.size(),
                    hits.size(), kMaxPacketRays));
  if (rays.empty()) return;
  if (rays.size() <= 4)
    intersectPacket<4, RTCRayHit4>(scene_, rays, hits);
  else if (rays.size() <= 8)
    intersectPacket<8, RTCRayHit8>(scene_, rays, hits);
  else
    intersectPacket<16, RTCRayHit16>(scene_, rays, hits);
}

bool EmbreeScene::occluded(const Vec3& origin, const Vec3& dir, float tMax, float time) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray = makeEmbreeRay(origin, dir, tMax, time);
  rtcOccluded1(scene_, &ctx, &ray);
  return ray.tfar < 0;  // Embree sets tfar to -inf on a hit
}

}  // namespace tessera
