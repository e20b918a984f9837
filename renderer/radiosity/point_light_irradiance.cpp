#include "renderer/radiosity/point_light_irradiance.h"

#include <tbb/parallel_for.h>

#include <cmath>

namespace tessera::radiosity {

std::vector<RgbD> pointLightIrradiance(const PatchScene& scene,
                                       const std::vector<RadiosityPointLight>& lights) {
  if (lights.empty()) return {};
  const PatchMesh& mesh = scene.mesh();
  std::vector<RgbD> irradiance(mesh.patches.size(), RgbD(0.0));
  tbb::parallel_for(size_t{0}, mesh.patches.size(), [&](size_t i) {
    const Patch& patch = mesh.patches[i];
    RgbD sum(0.0);
    for (const RadiosityPointLight& light : lights) {
      const Imath::V3f toLight = light.position - patch.centre;
      const double r2 = Imath::V3d(toLight).length2();
      if (!(r2 > 0.0)) continue;
      const double r = std::sqrt(r2);
      const double cosine = Imath::V3d(patch.normal).dot(Imath::V3d(toLight)) / r;
      if (cosine <= 0.0) continue;
      if (scene.occluded(patch.centre, toLight, 1e-4f, 1.0f - 1e-4f)) continue;
      const Imath::V3f towardsPatch = -toLight / static_cast<float>(r);
      sum += toRgbD(light.intensityTowards(towardsPatch)) * (cosine / r2);
    }
    irradiance[i] = sum;
  });
  return irradiance;
}

}  // namespace tessera::radiosity
