#include "node/quality_presets.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

namespace tessera::node {

const std::vector<QualityPreset>& qualityPresets() {
  // Chosen from the tradeoff ladders of docs/ACCURACY.md; change them only with new measurements.
  static const std::vector<QualityPreset> presets = {
      {"draft", 4, 0.0, 4, 3, 32, 0.05},
      {"preview", 16, 0.0, 16, 5, 64, 0.02},
      {"final", 64, 0.0, 16, 8, 128, 0.01},
      {"reference", 1024, 0.0, 64, 64, 256, 0.001},
  };
  return presets;
}

std::vector<std::string> qualityPresetNames() {
  std::vector<std::string> names;
  for (const auto& p : qualityPresets()) names.push_back(p.name);
  return names;
}

const QualityPreset& qualityPreset(const std::string& name) {
  for (const auto& p : qualityPresets())
    if (p.name == name) return p;
  throw std::invalid_argument(fmt::format("--quality: unknown preset '{}' (expected one of {})",
                                          name, fmt::join(qualityPresetNames(), ", ")));
}

void applyQualityPreset(const QualityPreset& preset, v1::Scene& scene) {
  auto* r = scene.mutable_render();
  r->set_samples_per_pixel(preset.samplesPerPixel);
  r->set_adaptive_threshold(preset.adaptiveThreshold);
  r->set_light_zones(preset.lightZones);
  r->set_max_depth(preset.maxDepth);
  auto* rad = r->mutable_radiosity();
  rad->set_hemicube_resolution(preset.hemicubeResolution);
  rad->set_shooting_threshold(preset.shootingThreshold);
}

}  // namespace tessera::node
