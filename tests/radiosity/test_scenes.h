#pragma once
// Small scenes built from quads and polygons, and helpers that turn patch rows into
// surface-to-surface form factors, shared by the radiosity tests.
#include <Imath/ImathVec.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "renderer/radiosity/form_factor_calculator.h"
#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/radiosity_surface.h"

namespace tessera::radiosity::testing {

// A parallelogram corner, corner + e1, corner + e1 + e2, corner + e2, facing e1 x e2.
inline RadiositySurface quad(Imath::V3f corner, Imath::V3f e1, Imath::V3f e2,
                             Imath::C3f rho = Imath::C3f(0.0f),
                             Imath::C3f emission = Imath::C3f(0.0f)) {
  RadiositySurface s;
  s.name = "quad";
  s.positions = {corner, corner + e1, corner + e1 + e2, corner + e2};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.reflectivity = rho;
  s.emission = emission;
  return s;
}

// A disk as a fan of `segments` triangles, its radius enlarged so the polygon has the disk's
// exact area (the first-order error of the polygon then cancels).
inline RadiositySurface disk(Imath::V3f centre, Imath::V3f normal, double radius, int segments) {
  const double pi = std::numbers::pi;
  const double polygonRatio = segments / (2.0 * pi) * std::sin(2.0 * pi / segments);
  const double r = radius / std::sqrt(polygonRatio);
  normal.normalize();
  Imath::V3f t = std::abs(normal.x) < 0.9f ? Imath::V3f(1, 0, 0) : Imath::V3f(0, 1, 0);
  t = (t - normal * t.dot(normal)).normalized();
  const Imath::V3f b = normal.cross(t);
  RadiositySurface s;
  s.name = "disk";
  s.positions.push_back(centre);
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * pi * k / segments;
    s.positions.push_back(centre + t * static_cast<float>(r * std::cos(a)) +
                          b * static_cast<float>(r * std::sin(a)));
  }
  for (int k = 0; k < segments; ++k)
    s.triangles.push_back(
        {0, static_cast<uint32_t>(1 + k), static_cast<uint32_t>(1 + (k + 1) % segments)});
  return s;
}

// The six inside faces of an axis-aligned box [0, size]^3, normals pointing in:
// 0 floor (y=0), 1 ceiling (y=size), 2 x=0, 3 x=size, 4 z=0, 5 z=size.
inline std::vector<RadiositySurface> closedBox(float size, Imath::C3f rho) {
  const Imath::V3f o(0.0f), X(size, 0, 0), Y(0, size, 0), Z(0, 0, size);
  std::vector<RadiositySurface> faces = {
      quad(o, Z, X, rho), quad(Y, X, Z, rho), quad(o, Y, Z, rho),
      quad(X, Z, Y, rho), quad(o, X, Y, rho), quad(Z, Y, X, rho),
  };
  const char* names[6] = {"floor", "ceiling", "x0", "x1", "z0", "z1"};
  for (int k = 0; k < 6; ++k) faces[k].name = names[k];
  return faces;
}

// A Cornell-like room: a unit box open at the front (z = 0), white floor, ceiling and back
// wall, red left and green right walls, and a small emitting quad just below the ceiling.
// Surfaces: 0 floor, 1 ceiling, 2 back, 3 left (red), 4 right (green), 5 light.
inline std::vector<RadiositySurface> cornellLikeRoom(float lightExitance = 10.0f) {
  const Imath::C3f white(0.725f, 0.71f, 0.68f), red(0.63f, 0.065f, 0.05f),
      green(0.14f, 0.45f, 0.091f);
  const Imath::V3f o(0.0f), X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  std::vector<RadiositySurface> room = {
      quad(o, Z, X, white),
      quad(Y, X, Z, white),
      quad(Z, Y, X, white),
      quad(X, Z, Y, red),
      quad(o, Y, Z, green),
      quad(Imath::V3f(0.35f, 0.999f, 0.35f), Imath::V3f(0.3f, 0, 0), Imath::V3f(0, 0, 0.3f),
           Imath::C3f(0.0f), Imath::C3f(lightExitance)),
  };
  const char* names[6] = {"floor", "ceiling", "back", "left", "right", "light"};
  for (int k = 0; k < 6; ++k) room[k].name = names[k];
  return room;
}

// Patches, Embree scene and form-factor calculator for a list of surfaces.
struct PatchedScene {
  PatchMesh mesh;
  std::unique_ptr<PatchScene> scene;
  std::unique_ptr<FormFactorCalculator> calculator;

  PatchedScene(const std::vector<RadiositySurface>& surfaces, const RadiositySettings& settings) {
    mesh = buildPatchMesh(surfaces, settings.patchSize, settings.maxPatches, settings.shooterGroup);
    scene = std::make_unique<PatchScene>(mesh);
    calculator = makeFormFactorCalculator(*scene, settings);
  }

  // Surface-to-surface form factors F[a][b] for all pairs, each row computed once.
  std::vector<std::vector<double>> surfaceMatrix(int surfaces) const {
    std::vector<std::vector<double>> f(surfaces, std::vector<double>(surfaces, 0.0));
    std::vector<double> area(surfaces, 0.0);
    FormFactorRow row;
    for (size_t i = 0; i < mesh.patches.size(); ++i) {
      const Patch& p = mesh.patches[i];
      calculator->computeRow(static_cast<int>(i), row);
      for (size_t j = 0; j < mesh.patches.size(); ++j)
        f[p.surface][mesh.patches[j].surface] += p.area * row.toPatch[j];
      area[p.surface] += p.area;
    }
    for (int a = 0; a < surfaces; ++a)
      for (int b = 0; b < surfaces; ++b) f[a][b] /= area[a];
    return f;
  }

  // Area-weighted mean over the patches of surface `from` of their form factors to all patches
  // of surface `to`: the surface-to-surface form factor.
  double surfaceFormFactor(int from, int to) const {
    double weighted = 0.0, area = 0.0;
    FormFactorRow row;
    for (size_t i = 0; i < mesh.patches.size(); ++i) {
      if (mesh.patches[i].surface != from) continue;
      calculator->computeRow(static_cast<int>(i), row);
      double sum = 0.0;
      for (size_t j = 0; j < mesh.patches.size(); ++j)
        if (mesh.patches[j].surface == to) sum += row.toPatch[j];
      weighted += sum * mesh.patches[i].area;
      area += mesh.patches[i].area;
    }
    return weighted / area;
  }
};

}  // namespace tessera::radiosity::testing
