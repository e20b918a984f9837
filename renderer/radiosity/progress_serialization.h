#pragma once
// ProgressiveProgress <-> bytes: what a farm master keeps durable between merged rounds, so a
// restarted master resumes at the last merged round with the same bits. Doubles travel
// unrounded; reading checks every count and value (RadiosityError names field and offset).
#include <cstdint>
#include <vector>

#include "renderer/radiosity/progressive_solver.h"

namespace tessera::radiosity {

std::vector<uint8_t> serializeProgress(uint64_t key, const ProgressiveProgress& progress);
ProgressiveProgress deserializeProgress(const std::vector<uint8_t>& bytes, uint64_t expectedKey,
                                        size_t patchCount);

}  // namespace tessera::radiosity
