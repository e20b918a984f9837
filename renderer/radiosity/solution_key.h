#pragma once
// The identity of a radiosity solution: a 64-bit FNV-1a hash of everything that changes the
// answer (geometry, reflectivity, emission, sidedness and the settings that affect the solve).
// Equal keys mean the cached solution can be reused, e.g. once for a whole static animation.
// Names of surfaces and the row cache budget do not take part: they do not change the result.
#include <cstdint>
#include <string>
#include <vector>

#include "renderer/radiosity/radiosity_point_light.h"
#include "renderer/radiosity/radiosity_settings.h"
#include "renderer/radiosity/radiosity_surface.h"

namespace tessera::radiosity {

uint64_t solutionKey(const std::vector<RadiositySurface>& surfaces,
                     const RadiositySettings& settings,
                     const std::vector<RadiosityPointLight>& pointLights = {});

// 16 lowercase hex digits, for file names and logs.
std::string keyToHex(uint64_t key);

}  // namespace tessera::radiosity
