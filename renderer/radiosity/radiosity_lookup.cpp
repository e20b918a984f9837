#include "renderer/radiosity/radiosity_lookup.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

namespace {

RadiositySample blend(const RadiositySolution& s, int patch, const std::array<uint32_t, 3>& v,
                      const float w[3], bool withAmbient) {
  RadiositySample out;
  out.patch = patch;
  for (int k = 0; k < 3; ++k) {
    out.radiosity += s.vertexRadiosity[v[k]] * w[k];
    out.indirect += s.vertexIndirect[v[k]] * w[k];
  }
  if (withAmbient) {
    const Imath::C3f extra = s.patchReflectivity[patch] * s.ambient;
    out.radiosity += extra;
    out.indirect += extra;
  }
  return out;
}

}  // namespace

RadiositySample lookupRadiosity(const RadiositySolution& s, int surface, int triangle, float u,
                                float v, bool back, bool withAmbient) {
  if (surface < 0 || static_cast<size_t>(surface) >= s.layout.size())
    throw RadiosityError(
        fmt::format("radiosity lookup: surface {} does not exist (the solution has {})", surface,
                    s.layout.size()));
  const auto& triangles = s.layout[surface];
  if (triangle < 0 || static_cast<size_t>(triangle) >= triangles.size())
    throw RadiosityError(fmt::format("radiosity lookup: surface {} has no triangle {} (it has {})",
                                     surface, triangle, triangles.size()));
  const TriangleLayout& layout = triangles[triangle];
  const int first = back ? layout.firstBack : layout.firstFront;
  if (layout.divisions == 0 || first < 0) return {};
  const int n = layout.divisions;
  // Clamp onto the triangle; NaN becomes 0.
  u = std::clamp(std::isfinite(u) ? u : 0.0f, 0.0f, 1.0f);
  v = std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f);
  if (u + v > 1.0f) {
    const float sum = u + v;
    u /= sum;
    v /= sum;
  }
  const float x = u * n, y = v * n;
  const int j = std::clamp(static_cast<int>(std::floor(y)), 0, n - 1);
  const int i = std::clamp(static_cast<int>(std::floor(x)), 0, n - 1 - j);
  const float fx = std::max(x - i, 0.0f), fy = std::max(y - j, 0.0f);
  const bool down = fx + fy > 1.0f && i + j < n - 1;
  const int patch = first + gridPatchOffset(n, i, j, down);
  std::array<uint32_t, 3> vertices = s.patchVertices[patch];
  // Back twins wind the other way; restore the grid order of the front patch.
  if (back) std::swap(vertices[1], vertices[2]);
  float w[3];
  if (!down) {
    // Up triangle (i,j), (i+1,j), (i,j+1).
    w[1] = std::min(fx, 1.0f);
    w[2] = std::min(fy, 1.0f - w[1]);
    w[0] = 1.0f - w[1] - w[2];
  } else {
    // Down triangle (i+1,j), (i+1,j+1), (i,j+1).
    w[0] = std::clamp(1.0f - fy, 0.0f, 1.0f);
    w[2] = std::clamp(1.0f - fx, 0.0f, 1.0f - w[0]);
    w[1] = 1.0f - w[0] - w[2];
  }
  return blend(s, patch, vertices, w, withAmbient);
}

RadiositySample lookupRadiosityAt(const RadiositySolution& s, const RadiositySurface& surface,
                                  int surfaceIndex, int triangle, const Imath::V3f& point,
                                  bool back, bool withAmbient) {
  if (triangle < 0 || static_cast<size_t>(triangle) >= surface.triangles.size())
    throw RadiosityError(fmt::format("radiosity lookup: surface {} has no triangle {} (it has {})",
                                     surfaceIndex, triangle, surface.triangles.size()));
  const auto& t = surface.triangles[triangle];
  for (uint32_t index : t)
    if (index >= surface.positions.size())
      throw RadiosityError(fmt::format("radiosity lookup: surface {} triangle {} uses vertex {}",
                                       surfaceIndex, triangle, index));
  const Imath::V3d p0(surface.positions[t[0]]), p1(surface.positions[t[1]]),
      p2(surface.positions[t[2]]);
  // Barycentrics by least squares on the two edges (the point's off-plane part drops out).
  const Imath::V3d e1 = p1 - p0, e2 = p2 - p0, d = Imath::V3d(point) - p0;
  const double a = e1.dot(e1), b = e1.dot(e2), c = e2.dot(e2);
  const double det = a * c - b * b;
  if (!(det > 0.0)) return {};
  const double u = (c * d.dot(e1) - b * d.dot(e2)) / det;
  const double v = (a * d.dot(e2) - b * d.dot(e1)) / det;
  return lookupRadiosity(s, surfaceIndex, triangle, static_cast<float>(u), static_cast<float>(v),
                         back, withAmbient);
}

RadiositySample lookupPatch(const RadiositySolution& s, int patch, float w1, float w2,
                            bool withAmbient) {
  if (patch < 0 || static_cast<size_t>(patch) >= s.patchCount())
    throw RadiosityError(fmt::format(
        "radiosity lookup: patch {} does not exist (the solution has {})", patch, s.patchCount()));
  w1 = std::clamp(std::isfinite(w1) ? w1 : 0.0f, 0.0f, 1.0f);
  w2 = std::clamp(std::isfinite(w2) ? w2 : 0.0f, 0.0f, 1.0f - w1);
  const float w[3] = {1.0f - w1 - w2, w1, w2};
  return blend(s, patch, s.patchVertices[patch], w, withAmbient);
}

}  // namespace tessera::radiosity
