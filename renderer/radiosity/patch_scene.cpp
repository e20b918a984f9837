#include "renderer/radiosity/patch_scene.h"

#include <limits>
#include <string>

#include "renderer/radiosity/radiosity_error.h"
#include "renderer/util/embree_device.h"
#include "renderer/util/embree_ray.h"

namespace tessera::radiosity {

PatchScene::PatchScene(const PatchMesh& mesh) : mesh_(mesh) {
  if (!device_) throw RadiosityError("radiosity: cannot create the Embree device");
  scene_ = rtcNewScene(device_.get());
  // Robust mode keeps shared edges watertight, so hemicube rays do not leak out of closed rooms.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  if (!mesh.geometry.empty()) {
    RTCGeometry geometry = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.vertexPositions.size()));
    auto* indices = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(uint32_t), mesh.geometry.size()));
    if (vertices && indices) {
      for (size_t v = 0; v < mesh.vertexPositions.size(); ++v) {
        vertices[3 * v + 0] = mesh.vertexPositions[v].x;
        vertices[3 * v + 1] = mesh.vertexPositions[v].y;
        vertices[3 * v + 2] = mesh.vertexPositions[v].z;
      }
      for (size_t t = 0; t < mesh.geometry.size(); ++t)
        for (int k = 0; k < 3; ++k) indices[3 * t + k] = mesh.geometry[t][k];
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(scene_);
  const std::string error = device_.takeError();
  if (!error.empty()) {
    rtcReleaseScene(scene_);  // the destructor does not run for a constructor that throws
    throw RadiosityError("radiosity: Embree failed to build the patch scene: " + error);
  }
}

PatchScene::~PatchScene() {
  if (scene_) rtcReleaseScene(scene_);
}

int PatchScene::firstHit(const Imath::V3f& origin, const Imath::V3f& dir, float tNear) const {
  rays_.fetch_add(1, std::memory_order_relaxed);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayHit;
  rayHit.ray.org_x = origin.x;
  rayHit.ray.org_y = origin.y;
  rayHit.ray.org_z = origin.z;
  rayHit.ray.dir_x = dir.x;
  rayHit.ray.dir_y = dir.y;
  rayHit.ray.dir_z = dir.z;
  rayHit.ray.tnear = tNear;
  rayHit.ray.tfar = std::numeric_limits<float>::infinity();
  rayHit.ray.time = 0.0f;
  rayHit.ray.mask = 0xFFFFFFFFu;
  rayHit.ray.id = 0;
  rayHit.ray.flags = 0;
  rayHit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayHit.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rayHit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &rayHit);
  if (rayHit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return kMiss;
  return sideOf(rayHit.hit.primID, dir);
}

int PatchScene::sideOf(unsigned primitive, const Imath::V3f& dir) const {
  const auto& sides = mesh_.geometryPatches[primitive];
  // Which side was hit is decided by our own patch normal, not Embree's winding convention.
  const Imath::V3f& frontNormal = mesh_.patches[sides[0]].normal;
  if (dir.dot(frontNormal) < 0.0f) return sides[0];
  return sides[1] >= 0 ? sides[1] : kBackOfOneSided;
}

void PatchScene::firstHits(const Imath::V3f& origin, const Imath::V3f* dirs, int count, float tNear,
                           int* seen) const {
  rays_.fetch_add(static_cast<uint64_t>(count), std::memory_order_relaxed);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) int valid[kPacket];
  alignas(64) RTCRayHit16 packet;
  for (int k = 0; k < kPacket; ++k) {
    const bool used = k < count;
    const Imath::V3f d = used ? dirs[k] : Imath::V3f(0.0f, 0.0f, 1.0f);
    valid[k] = used ? -1 : 0;
    packet.ray.org_x[k] = origin.x;
    packet.ray.org_y[k] = origin.y;
    packet.ray.org_z[k] = origin.z;
    packet.ray.dir_x[k] = d.x;
    packet.ray.dir_y[k] = d.y;
    packet.ray.dir_z[k] = d.z;
    packet.ray.tnear[k] = tNear;
    packet.ray.tfar[k] = std::numeric_limits<float>::infinity();
    packet.ray.time[k] = 0.0f;
    packet.ray.mask[k] = 0xFFFFFFFFu;
    packet.ray.id[k] = static_cast<unsigned>(k);
    packet.ray.flags[k] = 0;
    packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(valid, scene_, &context, &packet);
  for (int k = 0; k < count; ++k)
    seen[k] = packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID
                  ? kMiss
                  : sideOf(packet.hit.primID[k], dirs[k]);
}

bool PatchScene::occluded(const Imath::V3f& origin, const Imath::V3f& dir, float tNear,
                          float tFar) const {
  rays_.fetch_add(1, std::memory_order_relaxed);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray = makeEmbreeRay(origin, dir, tFar, 0.0f, tNear);
  rtcOccluded1(scene_, &context, &ray);
  return ray.tfar < 0.0f;
}

}  // namespace tessera::radiosity
