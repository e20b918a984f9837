#pragma once
// The direct irradiance (W/m^2 per channel) that point lights deliver at each patch centre:
// H = I(direction) cos(theta) / r^2 when the segment to the light is unoccluded (Embree).
#include <vector>

#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/radiosity_point_light.h"
#include "renderer/radiosity/rgb.h"

namespace tessera::radiosity {

// One entry per patch; empty when there are no lights.
std::vector<RgbD> pointLightIrradiance(const PatchScene& scene,
                                       const std::vector<RadiosityPointLight>& lights);

}  // namespace tessera::radiosity
