#pragma once
// Bytes for shooting rounds run as farm tasks: the master sends (state, shooters), a worker that
// has the same patch mesh (rebuilt from the same scene, checked by the solution key) returns the
// round's delta, and the master applies the deltas in a fixed order. Doubles travel unrounded,
// so a remote round gives the same bytes as a local one. Reading checks every count and value.
#include <cstdint>
#include <vector>

#include "renderer/radiosity/radiosity_state.h"
#include "renderer/radiosity/shooting_round.h"

namespace tessera::radiosity {

struct RoundTask {
  uint64_t key = 0;  // solutionKey() of the scene and settings the state belongs to
  RadiosityState state;
  std::vector<int> shooters;
};

std::vector<uint8_t> serializeRoundTask(const RoundTask& task);
RoundTask deserializeRoundTask(const std::vector<uint8_t>& bytes);

// The delta with its key, so a result for another scene is refused.
std::vector<uint8_t> serializeRoundDelta(uint64_t key, const RoundDelta& delta);
RoundDelta deserializeRoundDelta(const std::vector<uint8_t>& bytes, uint64_t expectedKey);

}  // namespace tessera::radiosity
