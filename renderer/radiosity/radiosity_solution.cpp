#include "renderer/radiosity/radiosity_solution.h"

#include <algorithm>

namespace tessera::radiosity {

Imath::C3f RadiositySolution::patchIndirect(size_t patch) const {
  const Imath::C3f d = patchRadiosity[patch] - patchEmission[patch] - patchDirect[patch];
  return Imath::C3f(std::max(d.x, 0.0f), std::max(d.y, 0.0f), std::max(d.z, 0.0f));
}

RadiositySolution makeSolution(const PatchMesh& mesh, const RadiosityState& state,
                               const SolveReport& report, uint64_t key) {
  RadiositySolution solution;
  solution.key = key;
  solution.report = report;
  solution.layout = mesh.layout;
  const size_t n = mesh.patches.size();
  solution.patchVertices.reserve(n);
  RgbD unshotArea(0.0), rhoArea(0.0);
  double totalArea = 0.0;
  std::vector<RgbD> vertexB(mesh.vertexPositions.size(), RgbD(0.0));
  std::vector<RgbD> vertexIndirect(mesh.vertexPositions.size(), RgbD(0.0));
  std::vector<double> vertexArea(mesh.vertexPositions.size(), 0.0);
  for (size_t i = 0; i < n; ++i) {
    const Patch& p = mesh.patches[i];
    solution.patchVertices.push_back(p.vertices);
    solution.patchRadiosity.push_back(toC3f(state.radiosity[i]));
    solution.patchEmission.push_back(p.emission);
    solution.patchDirect.push_back(toC3f(state.direct[i]));
    solution.patchReflectivity.push_back(p.reflectivity);
    unshotArea += state.unshot[i] * p.area;
    rhoArea += toRgbD(p.reflectivity) * p.area;
    totalArea += p.area;
    RgbD indirect = state.radiosity[i] - toRgbD(p.emission) - state.direct[i];
    indirect =
        RgbD(std::max(indirect.x, 0.0), std::max(indirect.y, 0.0), std::max(indirect.z, 0.0));
    for (uint32_t v : p.vertices) {
      vertexB[v] += state.radiosity[i] * p.area;
      vertexIndirect[v] += indirect * p.area;
      vertexArea[v] += p.area;
    }
  }
  if (totalArea > 0.0) {
    const RgbD meanRho = rhoArea / totalArea;
    const RgbD meanUnshot = unshotArea / totalArea;
    // The unshot power, shot, would land in the proportion the shots so far did (all of it in
    // a closed room); each bounce keeps mean rho of what lands.
    const double f = std::clamp(report.landedFraction, 0.0, 1.0);
    solution.ambient = toC3f(RgbD(f * meanUnshot.x / (1.0 - f * meanRho.x),
                                  f * meanUnshot.y / (1.0 - f * meanRho.y),
                                  f * meanUnshot.z / (1.0 - f * meanRho.z)));
  }
  for (size_t v = 0; v < vertexB.size(); ++v) {
    const double w = vertexArea[v] > 0.0 ? 1.0 / vertexArea[v] : 0.0;
    vertexB[v] *= w;
    vertexIndirect[v] *= w;
  }
  // T-junction vertices take the coarse side's interpolated value: no seam across the edge.
  for (const TJunction& j : mesh.tJunctions) {
    vertexB[j.vertex] = vertexB[j.from] * (1.0 - j.t) + vertexB[j.to] * double(j.t);
    vertexIndirect[j.vertex] =
        vertexIndirect[j.from] * (1.0 - j.t) + vertexIndirect[j.to] * double(j.t);
  }
  for (size_t v = 0; v < vertexB.size(); ++v) {
    solution.vertexRadiosity.push_back(toC3f(vertexB[v]));
    solution.vertexIndirect.push_back(toC3f(vertexIndirect[v]));
  }
  return solution;
}

}  // namespace tessera::radiosity
