#pragma once
// What a farm solve needs before its first round: the solution key, the settings, the patch mesh
// and each patch's irradiance from point lights. One worker computes it from the scene (meshing
// needs the frame built, its textures decoded for the patches' reflectivity, and the point
// lights' shadow rays need the patches' BVH) and ships it to the master, which then chooses
// shooters and merges rounds without building anything. `needed` false says the frame has no
// progressive solve for the farm to run (its workers make whatever the renderer needs alone).
//
// Bytes: little-endian, versioned ("TSRADPRP" + u32 version), no padding; reading checks every
// count, index and value and throws RadiosityError naming the field and offset at fault.
#include <cstdint>
#include <vector>

#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/radiosity_settings.h"
#include "renderer/radiosity/rgb.h"

namespace tessera::radiosity {

struct PreparedSolve {
  bool needed = false;
  uint64_t key = 0;  // solutionKey() of the frame's surfaces, settings and point lights
  RadiositySettings settings;
  PatchMesh mesh;
  std::vector<RgbD> pointIrradiance;  // per patch (empty: no point lights)
};

std::vector<uint8_t> serializePreparedSolve(const PreparedSolve& prepared);
PreparedSolve deserializePreparedSolve(const std::vector<uint8_t>& bytes);

}  // namespace tessera::radiosity
