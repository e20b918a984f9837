#include "renderer/radiosity/quadric_mesh.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

namespace {

constexpr double kPi = 3.14159265358979323846;

int divisions(double length, double edge, int lo, int hi) {
  const double n = std::ceil(length / edge - 1e-9);
  return static_cast<int>(std::clamp(n, static_cast<double>(lo), static_cast<double>(hi)));
}

// Puts the triangle's front side where `outward` points.
void addTriangle(QuadricMesh& mesh, uint32_t a, uint32_t b, uint32_t c, const Imath::V3f& outward) {
  const auto& p = mesh.positions;
  const Imath::V3f n = (p[b] - p[a]).cross(p[c] - p[a]);
  if (n.dot(outward) < 0) std::swap(b, c);
  mesh.triangles.push_back({a, b, c});
}

// Barycentric (u, v) of the point where the ray origin + t dir meets the triangle's plane, and
// how far outside the triangle it is (0 inside).
struct Projection {
  float u = 0, v = 0, outside = 0;
};
Projection project(const QuadricMesh& mesh, int triangle, const Imath::V3f& origin,
                   const Imath::V3f& dir) {
  const auto& t = mesh.triangles[triangle];
  const Imath::V3f p0 = mesh.positions[t[0]], e1 = mesh.positions[t[1]] - p0,
                   e2 = mesh.positions[t[2]] - p0;
  const Imath::V3f n = e1.cross(e2);
  const float denominator = dir.dot(n);
  Imath::V3f q = origin;
  if (std::fabs(denominator) > 1e-20f) q = origin + dir * ((p0 - origin).dot(n) / denominator);
  // Solve q - p0 = u e1 + v e2 in the plane (normal equations).
  const Imath::V3f w = q - p0;
  const float d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
  const float w1 = w.dot(e1), w2 = w.dot(e2);
  const float det = d11 * d22 - d12 * d12;
  Projection out;
  if (!(std::fabs(det) > 0)) return out;
  out.u = (d22 * w1 - d12 * w2) / det;
  out.v = (d11 * w2 - d12 * w1) / det;
  out.outside =
      std::max(0.0f, -out.u) + std::max(0.0f, -out.v) + std::max(0.0f, out.u + out.v - 1.0f);
  return out;
}

QuadricMeshPoint bestOf(const QuadricMesh& mesh, const int* candidates, int count,
                        const Imath::V3f& origin, const Imath::V3f& dir) {
  QuadricMeshPoint best;
  float bestOutside = std::numeric_limits<float>::infinity();
  for (int k = 0; k < count; ++k) {
    const Projection p = project(mesh, candidates[k], origin, dir);
    if (p.outside < bestOutside) {
      bestOutside = p.outside;
      best = {candidates[k], p.u, p.v};
    }
  }
  // Clamped into the triangle: points between a chord and its arc belong to the edge.
  best.u = std::max(0.0f, best.u);
  best.v = std::max(0.0f, best.v);
  if (const float sum = best.u + best.v; sum > 1.0f) {
    best.u /= sum;
    best.v /= sum;
  }
  return best;
}

}  // namespace

QuadricMesh meshSphere(const Imath::V3f& centre, float radius, double edge) {
  if (!(radius > 0) || !(edge > 0))
    throw RadiosityError(
        fmt::format("sphere mesh: radius {} and edge {} must be positive", radius, edge));
  QuadricMesh mesh;
  mesh.kind = QuadricMesh::Kind::kSphere;
  mesh.centre = centre;
  mesh.radius = radius;
  mesh.segments = divisions(2 * kPi * radius, edge, 8, 128);
  mesh.rings = divisions(kPi * radius, edge, 4, 64);
  const int S = mesh.segments, R = mesh.rings;
  auto point = [&](double theta, double phi) {
    return centre + Imath::V3f(static_cast<float>(std::sin(theta) * std::cos(phi)),
                               static_cast<float>(std::cos(theta)),
                               static_cast<float>(std::sin(theta) * std::sin(phi))) *
                        radius;
  };
  mesh.positions.push_back(centre + Imath::V3f(0, radius, 0));  // north pole
  for (int i = 1; i < R; ++i)
    for (int j = 0; j < S; ++j) mesh.positions.push_back(point(kPi * i / R, 2 * kPi * j / S - kPi));
  mesh.positions.push_back(centre - Imath::V3f(0, radius, 0));  // south pole
  const uint32_t south = static_cast<uint32_t>(mesh.positions.size() - 1);
  auto ring = [&](int i, int j) { return static_cast<uint32_t>(1 + (i - 1) * S + (j % S)); };
  auto outward = [&](uint32_t a, uint32_t b, uint32_t c) {
    return (mesh.positions[a] + mesh.positions[b] + mesh.positions[c]) / 3.0f - centre;
  };
  // Cells in (ring band, segment) order: cap, bands of two triangles, cap.
  for (int j = 0; j < S; ++j)
    addTriangle(mesh, 0, ring(1, j), ring(1, j + 1), outward(0, ring(1, j), ring(1, j + 1)));
  for (int i = 1; i + 1 < R; ++i)
    for (int j = 0; j < S; ++j) {
      const uint32_t a = ring(i, j), b = ring(i + 1, j), c = ring(i + 1, j + 1), d = ring(i, j + 1);
      addTriangle(mesh, a, b, c, outward(a, b, c));
      addTriangle(mesh, a, c, d, outward(a, c, d));
    }
  for (int j = 0; j < S; ++j)
    addTriangle(mesh, south, ring(R - 1, j + 1), ring(R - 1, j),
                outward(south, ring(R - 1, j + 1), ring(R - 1, j)));
  return mesh;
}

QuadricMesh meshDisk(const Imath::V3f& centre, const Imath::V3f& normal, float radius,
                     double edge) {
  if (!(radius > 0) || !(edge > 0))
    throw RadiosityError(
        fmt::format("disk mesh: radius {} and edge {} must be positive", radius, edge));
  const float length = normal.length();
  if (!(length > 0) || !std::isfinite(length))
    throw RadiosityError("disk mesh: the normal has no direction");
  QuadricMesh mesh;
  mesh.kind = QuadricMesh::Kind::kDisk;
  mesh.centre = centre;
  mesh.radius = radius;
  mesh.normal = normal / length;
  const Imath::V3f helper =
      std::fabs(mesh.normal.x) < 0.9f ? Imath::V3f(1, 0, 0) : Imath::V3f(0, 1, 0);
  mesh.axisU = helper.cross(mesh.normal).normalized();
  mesh.axisV = mesh.normal.cross(mesh.axisU);
  mesh.segments = divisions(2 * kPi * radius, edge, 8, 128);
  mesh.rings = divisions(radius, edge, 1, 64);
  const int S = mesh.segments, R = mesh.rings;
  mesh.positions.push_back(centre);
  for (int k = 1; k <= R; ++k)
    for (int j = 0; j < S; ++j) {
      const double phi = 2 * kPi * j / S, rho = static_cast<double>(radius) * k / R;
      mesh.positions.push_back(centre + mesh.axisU * static_cast<float>(rho * std::cos(phi)) +
                               mesh.axisV * static_cast<float>(rho * std::sin(phi)));
    }
  auto ring = [&](int k, int j) { return static_cast<uint32_t>(1 + (k - 1) * S + (j % S)); };
  for (int j = 0; j < S; ++j) addTriangle(mesh, 0, ring(1, j), ring(1, j + 1), mesh.normal);
  for (int k = 1; k < R; ++k)
    for (int j = 0; j < S; ++j) {
      const uint32_t a = ring(k, j), b = ring(k + 1, j), c = ring(k + 1, j + 1), d = ring(k, j + 1);
      addTriangle(mesh, a, b, c, mesh.normal);
      addTriangle(mesh, a, c, d, mesh.normal);
    }
  return mesh;
}

QuadricMeshPoint locateOnQuadric(const QuadricMesh& mesh, const Imath::V3f& p) {
  const int S = mesh.segments, R = mesh.rings;
  const bool sphere = mesh.kind == QuadricMesh::Kind::kSphere;
  const Imath::V3f local = p - mesh.centre;
  // Band (latitude or ring) and segment of the exact point. Segment edges lie in planes through
  // the axis, so the segment is exact; band edges are chords, so the point may lie in a
  // neighbouring band's triangles: those are candidates too.
  int band = 0, segment = 0;
  Imath::V3f origin = p, dir = mesh.normal;
  if (sphere) {
    const float length = local.length();
    const Imath::V3f n = length > 0 ? local / length : Imath::V3f(0, 1, 0);
    const double theta = std::acos(std::clamp(static_cast<double>(n.y), -1.0, 1.0));
    const double phi = std::atan2(static_cast<double>(n.z), static_cast<double>(n.x));
    band = std::clamp(static_cast<int>(theta / kPi * R), 0, R - 1);
    segment = std::clamp(static_cast<int>((phi + kPi) / (2 * kPi) * S), 0, S - 1);
    origin = mesh.centre;  // projected radially onto the triangles
    dir = n;
  } else {
    const double x = local.dot(mesh.axisU), y = local.dot(mesh.axisV);
    double phi = std::atan2(y, x);
    if (phi < 0) phi += 2 * kPi;
    band = std::clamp(static_cast<int>(std::hypot(x, y) / mesh.radius * R), 0, R - 1);
    segment = std::clamp(static_cast<int>(phi / (2 * kPi) * S), 0, S - 1);
  }
  // Triangles of (band, segment): one in a cap or the disk's centre, two in a band.
  int candidates[6];
  int count = 0;
  for (int b = std::max(0, band - 1); b <= std::min(R - 1, band + 1); ++b) {
    if (b == 0) {
      candidates[count++] = segment;
    } else if (sphere && b == R - 1) {
      candidates[count++] = S + (R - 2) * 2 * S + segment;
    } else {
      candidates[count++] = S + (b - 1) * 2 * S + 2 * segment;
      candidates[count++] = S + (b - 1) * 2 * S + 2 * segment + 1;
    }
  }
  return bestOf(mesh, candidates, count, origin, dir);
}

}  // namespace tessera::radiosity
