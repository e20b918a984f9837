#include "renderer/radiosity/shooting_round.h"

#include <algorithm>
#include <string>

#include "renderer/radiosity/round_partial.h"

namespace tessera::radiosity {

RoundDelta shootRound(const PatchMesh& mesh, const FormFactorRows& rows,
                      const RadiosityState& state, const std::vector<int>& shooters) {
  // One part covering the whole round: the same fixed-point sums as any split of it.
  const RoundInput input = makeRoundInput(mesh, 0, 0, state, shooters);
  return mergePartials(input, {shootPartial(mesh, rows, input, 0, 1)}, mesh.patches.size());
}

void applyRound(const PatchMesh& mesh, RadiosityState& state, const RoundDelta& delta) {
  for (int s : delta.shooters)
    for (const uint32_t* m = mesh.shooters.begin(s); m != mesh.shooters.end(s); ++m) {
      state.unshot[*m] = RgbD(0.0);
      state.unshotEmission[*m] = RgbD(0.0);
    }
  for (size_t j = 0; j < delta.received.size(); ++j) {
    state.radiosity[j] += delta.received[j];
    state.unshot[j] += delta.received[j];
    state.direct[j] += delta.receivedDirect[j];
  }
}

std::vector<int> chooseShooters(const PatchMesh& mesh, const RadiosityState& state, int count) {
  std::vector<std::pair<double, int>> candidates;
  for (size_t g = 0; g < mesh.shooters.size(); ++g) {
    double power = 0.0;
    for (const uint32_t* m = mesh.shooters.begin(g); m != mesh.shooters.end(g); ++m)
      power += channelSum(state.unshot[*m]) * mesh.patches[*m].area;
    if (power > 0.0) candidates.emplace_back(power, static_cast<int>(g));
  }
  const size_t k = std::min(candidates.size(), static_cast<size_t>(std::max(count, 0)));
  auto larger = [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  };
  std::partial_sort(candidates.begin(), candidates.begin() + k, candidates.end(), larger);
  std::vector<int> shooters;
  for (size_t i = 0; i < k; ++i) shooters.push_back(candidates[i].second);
  return shooters;
}

}  // namespace tessera::radiosity
