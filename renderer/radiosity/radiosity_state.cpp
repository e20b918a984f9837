#include "renderer/radiosity/radiosity_state.h"

namespace tessera::radiosity {

RadiosityState RadiosityState::initial(const PatchMesh& mesh,
                                       const std::vector<RgbD>& pointIrradiance) {
  RadiosityState state;
  const size_t n = mesh.patches.size();
  state.radiosity.resize(n);
  state.unshot.resize(n);
  state.unshotEmission.resize(n);
  state.direct.assign(n, RgbD(0.0));
  for (size_t i = 0; i < n; ++i) {
    const RgbD e = toRgbD(mesh.patches[i].emission);
    state.radiosity[i] = state.unshot[i] = state.unshotEmission[i] = e;
    if (!pointIrradiance.empty()) {
      const RgbD reflected = times(toRgbD(mesh.patches[i].reflectivity), pointIrradiance[i]);
      state.radiosity[i] += reflected;
      state.unshot[i] += reflected;
      state.direct[i] = reflected;
    }
  }
  return state;
}

double unshotPower(const PatchMesh& mesh, const RadiosityState& state) {
  double sum = 0.0;
  for (size_t i = 0; i < mesh.patches.size(); ++i)
    sum += channelSum(state.unshot[i]) * mesh.patches[i].area;
  return sum;
}

double emittedPower(const PatchMesh& mesh) {
  double sum = 0.0;
  for (const Patch& p : mesh.patches) sum += channelSum(toRgbD(p.emission)) * p.area;
  return sum;
}

}  // namespace tessera::radiosity
