#include "renderer/radiosity/form_factor_calculator.h"

#include "renderer/radiosity/hemicube.h"
#include "renderer/radiosity/ray_cast_form_factors.h"

namespace tessera::radiosity {

std::unique_ptr<FormFactorCalculator> makeFormFactorCalculator(const PatchScene& scene,
                                                               const RadiositySettings& settings) {
  if (settings.method == FormFactorMethod::kRayCast)
    return std::make_unique<RayCastFormFactors>(scene, settings.raySamples);
  return std::make_unique<HemicubeFormFactors>(scene, settings.hemicubeResolution,
                                               settings.hemicubeOrigins);
}

}  // namespace tessera::radiosity
