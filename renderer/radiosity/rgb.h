#pragma once
// Radiometric RGB triples in double precision: solver state accumulates thousands of small shots,
// and float sums would make the result depend on the order more than the tolerances allow.
#include <Imath/ImathColor.h>

namespace tessera::radiosity {

using RgbD = Imath::Color3<double>;

inline RgbD toRgbD(const Imath::C3f& c) {
  return RgbD(c.x, c.y, c.z);
}
inline Imath::C3f toC3f(const RgbD& c) {
  return Imath::C3f(static_cast<float>(c.x), static_cast<float>(c.y), static_cast<float>(c.z));
}
// Component-wise product (Imath's operator* on colours is component-wise too; this says so).
inline RgbD times(const RgbD& a, const RgbD& b) {
  return RgbD(a.x * b.x, a.y * b.y, a.z * b.z);
}
inline double channelSum(const RgbD& c) {
  return c.x + c.y + c.z;
}

}  // namespace tessera::radiosity
