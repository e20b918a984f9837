#include "node/tradeoff/quality_presets.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

namespace tessera::node {

const std::vector<QualityPreset>& qualityPresets() {
  // Chosen from the measured Pareto fronts of docs/ACCURACY.md (tests/bench/tradeoff_presets.sh);
  // change them only with new measurements. The reference preset samples uniformly (no adaptive
  // subdivision), so it carries no bias from the noise estimate.
  static const std::vector<QualityPreset> presets = {
      // name, spp, adaptive threshold, light zones, max depth, hemicube resolution, shooting
      {"draft", 4, 0.2, 1, 3, 16, 0.01},
      {"preview", 16, 0.2, 16, 5, 32, 0.01},
      {"final", 64, 0.05, 16, 8, 64, 0.002},
      {"reference", 1024, 0.0, 16, 64, 128, 0.002},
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
  r->set_adaptive_max_samples(preset.maxSamplesPerPixel());  // the scene's own cap would skew it
  r->set_light_zones(preset.lightZones);
  r->set_max_depth(preset.maxDepth);
  auto* rad = r->mutable_radiosity();
  rad->set_hemicube_resolution(preset.hemicubeResolution);
  rad->set_shooting_threshold(preset.shootingThreshold);
}

}  // namespace tessera::node
