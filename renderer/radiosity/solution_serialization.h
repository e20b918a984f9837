#pragma once
// RadiositySolution <-> bytes, so the farm can ship a solution with tile tasks and cache it on
// disk. Little-endian, versioned ("TSRADSOL" + u32 version), no padding. Reading checks every
// count, index and value and throws RadiosityError naming the field and byte offset at fault;
// a truncated or corrupted buffer never crashes and never yields NaN.
#include <cstdint>
#include <string>
#include <vector>

#include "renderer/radiosity/radiosity_solution.h"

namespace tessera::radiosity {

std::vector<uint8_t> serializeSolution(const RadiositySolution& solution);
RadiositySolution deserializeSolution(const std::vector<uint8_t>& bytes);

}  // namespace tessera::radiosity
