#include "renderer/transforms.h"

#include <Imath/ImathMatrixAlgo.h>
#include <Imath/ImathQuat.h>

#include <algorithm>
#include <cmath>

namespace tessera {
namespace {

struct Decomposed {
  Imath::V3d scale{1, 1, 1};
  Imath::Quatd rotation;
  Imath::V3d translate{0, 0, 0};
  bool isMatrix = false;
  Imath::M44d matrix;
};

Decomposed decompose(const v1::Transform& t) {
  Decomposed d;
  if (t.matrix_size() == 16) {
    d.isMatrix = true;
    d.matrix = toMatrix(t);
    return d;
  }
  if (t.has_scale()) d.scale = Imath::V3d(t.scale().x(), t.scale().y(), t.scale().z());
  Imath::V3d axis(t.rotate_axis().x(), t.rotate_axis().y(), t.rotate_axis().z());
  if (t.rotate_degrees() != 0 && axis.length() > 0)
    d.rotation.setAxisAngle(axis.normalized(), t.rotate_degrees() * M_PI / 180.0);
  d.translate = Imath::V3d(t.translate().x(), t.translate().y(), t.translate().z());
  return d;
}

Imath::M44d compose(const Decomposed& d) {
  if (d.isMatrix) return d.matrix;
  Imath::M44d s, r, tr;
  s.setScale(d.scale);
  r = d.rotation.toMatrix44();
  tr.setTranslation(d.translate);
  return s * r * tr;
}

}  // namespace

Imath::M44d toMatrix(const v1::Transform& t) {
  if (t.matrix_size() == 16) {
    // Row-major in the file, acting on column vectors (the usual maths convention);
    // Imath acts on row vectors, so the file's matrix is transposed here.
    Imath::M44d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m[c][r] = t.matrix(4 * r + c);
    return m;
  }
  return compose(decompose(t));
}

Imath::M44d transformAt(const v1::Object& object, double time) {
  const auto& keys = object.animation().keyframes();
  if (keys.size() < 2) return toMatrix(object.transform());
  if (time <= keys[0].time()) return toMatrix(keys[0].transform());
  if (time >= keys[keys.size() - 1].time()) return toMatrix(keys[keys.size() - 1].transform());
  int i = 0;
  while (i + 1 < keys.size() && keys[i + 1].time() < time) ++i;
  double a = (time - keys[i].time()) / (keys[i + 1].time() - keys[i].time());
  Decomposed d0 = decompose(keys[i].transform());
  Decomposed d1 = decompose(keys[i + 1].transform());
  if (d0.isMatrix || d1.isMatrix) {
    // Matrices interpolate element-wise (exact for translations).
    Imath::M44d m0 = compose(d0), m1 = compose(d1), m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m[r][c] = (1 - a) * m0[r][c] + a * m1[r][c];
    return m;
  }
  Decomposed d;
  d.scale = (1 - a) * d0.scale + a * d1.scale;
  d.translate = (1 - a) * d0.translate + a * d1.translate;
  d.rotation = Imath::slerpShortestArc(d0.rotation, d1.rotation, a);
  return compose(d);
}

bool movesDuring(const v1::Object& object, double t0, double t1) {
  const auto& keys = object.animation().keyframes();
  if (keys.size() < 2 || t1 <= t0) return false;
  // Sample the keyframe times inside the interval and its ends: any difference means motion.
  Imath::M44d first = transformAt(object, t0);
  auto differs = [&](double t) {
    Imath::M44d m = transformAt(object, t);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        if (m[r][c] != first[r][c]) return true;
    return false;
  };
  if (differs(t1)) return true;
  for (const auto& k : keys)
    if (k.time() > t0 && k.time() < t1 && differs(k.time())) return true;
  return false;
}

}  // namespace tessera
