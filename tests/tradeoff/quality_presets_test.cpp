// The presets exist, are ordered from cheap to accurate, and apply before explicit flags.
#include "node/tradeoff/quality_presets.h"

#include <gtest/gtest.h>

#include "node/cli/render_options.h"
#include "renderer/scene_loader.h"

namespace tessera::node {
namespace {

TEST(QualityPresets, AllFourExistInOrderOfCost) {
  EXPECT_EQ(qualityPresetNames(),
            (std::vector<std::string>{"draft", "preview", "final", "reference"}));
  const auto& p = qualityPresets();
  for (size_t i = 1; i < p.size(); ++i) {
    SCOPED_TRACE(p[i].name);
    // Every knob that costs time is at least as generous as in the cheaper preset.
    EXPECT_GT(p[i].samplesPerPixel, p[i - 1].samplesPerPixel);
    // Even with adaptive subdivision at its cap, a preset traces no more than the next one.
    EXPECT_LE(p[i - 1].maxSamplesPerPixel(), p[i].samplesPerPixel);
    EXPECT_GE(p[i].maxDepth, p[i - 1].maxDepth);
    EXPECT_GE(p[i].lightZones, p[i - 1].lightZones);
    EXPECT_GE(p[i].hemicubeResolution, p[i - 1].hemicubeResolution);
    EXPECT_LE(p[i].shootingThreshold, p[i - 1].shootingThreshold);
  }
  EXPECT_EQ(qualityPreset("draft").name, "draft");
  EXPECT_EQ(qualityPreset("reference").samplesPerPixel, p.back().samplesPerPixel);
  EXPECT_EQ(qualityPreset("reference").adaptiveThreshold, 0.0);  // uniform: no adaptive bias
}

TEST(QualityPresets, UnknownNameIsAClearError) {
  try {
    qualityPreset("ultra");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown preset 'ultra'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("draft, preview, final, reference"), std::string::npos);
  }
}

TEST(QualityPresets, PresetOverridesTheSceneAndFlagsOverrideThePreset) {
  v1::Scene scene = parseScene(
      "camera { position { x: 0 y: 1 z: -4 } look_at { x: 0 y: 0 z: 0 } fov_degrees: 40 "
      "width: 8 height: 8 } render { samples_per_pixel: 7 max_depth: 40 light_zones: 2 }",
      "preset scene");
  RenderOverrides o;
  o.quality = "preview";
  o.maxDepth = 11;
  applyOverrides(o, scene);
  auto s = effectiveSettings(scene);
  const auto& preview = qualityPreset("preview");
  EXPECT_EQ(s.samplesPerPixel, preview.samplesPerPixel);
  EXPECT_EQ(s.adaptiveMaxSamples, preview.maxSamplesPerPixel());
  EXPECT_DOUBLE_EQ(s.adaptiveThreshold, preview.adaptiveThreshold);
  EXPECT_EQ(s.lightZones, preview.lightZones);
  EXPECT_EQ(s.maxDepth, 11u);  // the explicit flag wins
  EXPECT_EQ(scene.render().radiosity().hemicube_resolution(), preview.hemicubeResolution);
  EXPECT_DOUBLE_EQ(scene.render().radiosity().shooting_threshold(), preview.shootingThreshold);
}

}  // namespace
}  // namespace tessera::node
