#pragma once
// Quality presets: named points on the measured speed/accuracy trade-off of the sample scenes
// (docs/ACCURACY.md shows the Pareto fronts they were chosen from). A preset overrides the scene
// file's settings; explicit command-line flags override the preset.
#include <cstdint>
#include <string>
#include <vector>

#include "tessera/v1/scene.pb.h"

namespace tessera::node {

struct QualityPreset {
  std::string name;
  uint32_t samplesPerPixel = 16;
  double adaptiveThreshold = 0;  // 0: no adaptive subdivision
  uint32_t lightZones = 16;      // default zones of area lights without their own count
  uint32_t maxDepth = 8;
  // Radiosity (used only by the radiosity and hybrid integrators).
  uint32_t hemicubeResolution = 128;
  double shootingThreshold = 0.01;
  // The most samples a pixel can get: adaptive subdivision goes up to 4 x samplesPerPixel.
  uint32_t maxSamplesPerPixel() const {
    return adaptiveThreshold > 0 ? 4 * samplesPerPixel : samplesPerPixel;
  }
};

// draft, preview, final, reference: cheapest first.
const std::vector<QualityPreset>& qualityPresets();

// Throws std::invalid_argument listing the known names.
const QualityPreset& qualityPreset(const std::string& name);

// The names, for CLI validation and messages.
std::vector<std::string> qualityPresetNames();

void applyQualityPreset(const QualityPreset& preset, v1::Scene& scene);

}  // namespace tessera::node
