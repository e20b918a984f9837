#pragma once
// Planar light shapes built in code for the light tests.
#include "renderer/lights.h"

namespace tessera::testing {

inline PlanarShape triangleShape(Vec3 a, Vec3 b, Vec3 c) {
  PlanarShape s;
  s.kind = PlanarShape::Kind::kTriangle;
  s.a = a;
  s.b = b;
  s.c = c;
  s.area = 0.5f * (b - a).cross(c - a).length();
  s.normal = (b - a).cross(c - a).normalized();
  return s;
}

// corner + s e1 + t e2; emits towards e1 x e2.
inline PlanarShape parallelogramShape(Vec3 corner, Vec3 e1, Vec3 e2) {
  PlanarShape s;
  s.kind = PlanarShape::Kind::kRectangle;
  s.a = corner;
  s.b = e1;
  s.c = e2;
  s.area = e1.cross(e2).length();
  s.normal = e1.cross(e2).normalized();
  return s;
}

inline PlanarShape diskShape(Vec3 centre, Vec3 normal, float radius) {
  PlanarShape s;
  s.kind = PlanarShape::Kind::kDisk;
  s.a = centre;
  s.normal = normal.normalized();
  s.radius = radius;
  Frame f = Frame::fromNormal(s.normal);
  s.diskU = f.t;
  s.diskV = f.b;
  s.area = kPi * radius * radius;
  return s;
}

}  // namespace tessera::testing
