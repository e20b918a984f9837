#pragma once
// Embree ray records with every field initialised (as Embree's minimal tutorial insists).
#include <embree3/rtcore.h>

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

}  // namespace tessera
