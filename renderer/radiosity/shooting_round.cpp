#include "renderer/radiosity/shooting_round.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <string>

#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {

namespace {

struct ShotResult {
  std::vector<RgbD> received;
  std::vector<RgbD> receivedDirect;
  ShotEnergy energy;
};

ShotResult shootOne(const PatchMesh& mesh, const FormFactorRows& rows, const RadiosityState& state,
                    int shooter) {
  const size_t n = mesh.patches.size();
  ShotResult result;
  result.received.assign(n, RgbD(0.0));
  result.receivedDirect.assign(n, RgbD(0.0));
  const RgbD shot = state.unshot[shooter];
  const RgbD shotEmission = state.unshotEmission[shooter];
  const double shooterArea = mesh.patches[shooter].area;
  const auto row = rows.row(shooter);
  double incidentFraction = 0.0;
  for (size_t j = 0; j < n; ++j) {
    const double f = row->toPatch[j];
    if (f == 0.0) continue;
    incidentFraction += f;
    const Patch& receiver = mesh.patches[j];
    const double scale = f * shooterArea / receiver.area;
    const RgbD rho = toRgbD(receiver.reflectivity);
    result.received[j] = times(rho, shot) * scale;
    result.receivedDirect[j] = times(rho, shotEmission) * scale;
    result.energy.reflected += result.received[j] * receiver.area;
  }
  result.energy.leaving = shot * shooterArea;
  result.energy.incident = shot * (shooterArea * incidentFraction);
  result.energy.escaped = shot * (shooterArea * row->escaped);
  return result;
}

}  // namespace

RoundDelta shootRound(const PatchMesh& mesh, const FormFactorRows& rows,
                      const RadiosityState& state, const std::vector<int>& shooters) {
  const size_t n = mesh.patches.size();
  std::vector<char> listed(n, 0);
  for (int s : shooters) {
    if (s < 0 || static_cast<size_t>(s) >= n)
      throw RadiosityError("shooting round: shooter " + std::to_string(s) +
                           " is not a patch (expected 0.." + std::to_string(n) + ")");
    if (listed[s])
      throw RadiosityError("shooting round: shooter " + std::to_string(s) + " is listed twice");
    listed[s] = 1;
  }
  std::vector<ShotResult> results(shooters.size());
  tbb::parallel_for(size_t{0}, shooters.size(),
                    [&](size_t k) { results[k] = shootOne(mesh, rows, state, shooters[k]); });
  RoundDelta delta;
  delta.shooters = shooters;
  delta.received.assign(n, RgbD(0.0));
  delta.receivedDirect.assign(n, RgbD(0.0));
  // Fixed order: the shooters' order, then patch order.
  for (const ShotResult& r : results) {
    for (size_t j = 0; j < n; ++j) {
      delta.received[j] += r.received[j];
      delta.receivedDirect[j] += r.receivedDirect[j];
    }
    delta.energy.push_back(r.energy);
  }
  return delta;
}

void applyRound(RadiosityState& state, const RoundDelta& delta) {
  for (int s : delta.shooters) {
    state.unshot[s] = RgbD(0.0);
    state.unshotEmission[s] = RgbD(0.0);
  }
  for (size_t j = 0; j < delta.received.size(); ++j) {
    state.radiosity[j] += delta.received[j];
    state.unshot[j] += delta.received[j];
    state.direct[j] += delta.receivedDirect[j];
  }
}

std::vector<int> chooseShooters(const PatchMesh& mesh, const RadiosityState& state, int count) {
  std::vector<std::pair<double, int>> candidates;
  for (size_t i = 0; i < mesh.patches.size(); ++i) {
    const double power = channelSum(state.unshot[i]) * mesh.patches[i].area;
    if (power > 0.0) candidates.emplace_back(power, static_cast<int>(i));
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
