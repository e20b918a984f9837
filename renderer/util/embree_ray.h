#pragma once
// Embree ray records with every field initialised (as Embree's minimal tutorial insists).
#include <embree3/rtcore.h>

#include <cstddef>

#include "renderer/util/math.h"

namespace tessera {

inline RTCRay makeEmbreeRay(const Vec3& origin, const Vec3& direction, float tfar, float time,
                            float tnear = 0.0f) {
  RTCRay ray;
  ray.org_x = origin.x;
  ray.org_y = origin.y;
  ray.org_z = origin.z;
  ray.dir_x = direction.x;
  ray.dir_y = direction.y;
  ray.dir_z = direction.z;
  ray.tnear = tnear;
  ray.tfar = tfar;
  ray.time = time;
  ray.mask = 0xFFFFFFFF;
  ray.id = 0;
  ray.flags = 0;
  return ray;
}

inline RTCRayHit makeEmbreeRayHit(const Vec3& origin, const Vec3& direction, float tfar,
                                  float time) {
  RTCRayHit rh;
  rh.ray = makeEmbreeRay(origin, direction, tfar, time);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// Lane `i` of a ray packet (RTCRayHit4, RTCRayHit8 or RTCRayHit16), every field initialised as
// makeEmbreeRayHit initialises a single ray's.
template <typename RayHitN>
inline void setEmbreePacketLane(RayHitN& packet, size_t i, const Vec3& origin,
                                const Vec3& direction, float tfar, float time) {
  packet.ray.org_x[i] = origin.x;
  packet.ray.org_y[i] = origin.y;
  packet.ray.org_z[i] = origin.z;
  packet.ray.tnear[i] = 0.0f;
  packet.ray.dir_x[i] = direction.x;
  packet.ray.dir_y[i] = direction.y;
  packet.ray.dir_z[i] = direction.z;
  packet.ray.time[i] = time;
  packet.ray.tfar[i] = tfar;
  packet.ray.mask[i] = 0xFFFFFFFF;
  packet.ray.id[i] = static_cast<unsigned>(i);
  packet.ray.flags[i] = 0;
  packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  packet.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
  packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace tessera
