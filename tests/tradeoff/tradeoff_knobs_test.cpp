// Knob parsing: every bad name or value is an error naming the knob; the ladder is the grid.
#include "node/tradeoff/tradeoff_knobs.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "node/tradeoff/quality_presets.h"
#include "renderer/scene_loader.h"

namespace tessera::node {
namespace {

// The message of the std::invalid_argument `f` throws, or "" when it does not throw.
template <typename F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TradeoffKnobs, ParsesNamesAndValues) {
  Knob k = parseKnob("spp=1,4,16");
  EXPECT_EQ(k.name, "spp");
  EXPECT_EQ(k.values, (std::vector<std::string>{"1", "4", "16"}));
  EXPECT_EQ(parseKnob("integrator=path,distributed").values.size(), 2u);
  EXPECT_EQ(parseKnob("shooting-threshold=0.1,0.001").values[1], "0.001");
}

TEST(TradeoffKnobs, BadNamesAndValuesNameTheKnob) {
  EXPECT_NE(errorOf([] { parseKnob("sppp=1,2"); }).find("sppp: unknown knob"), std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("spp"); }).find("expected NAME=v1,v2"), std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("spp=4,0"); }).find("--knob spp: bad value '0'"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("spp=4,x"); }).find("bad value 'x'"), std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("spp=4,,8"); }).find("empty value"), std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("max-depth=2.5"); }).find("max-depth: bad value '2.5'"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("shooting-threshold=1"); }).find("shooting-threshold"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("hemicube-resolution=33"); }).find("even integer"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("patch-size=0"); }).find("patch-size: bad value '0'"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("adaptive-threshold=-1"); }).find("adaptive-threshold"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("integrator=whitted"); }).find("integrator: bad value"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("quality=ultra"); }).find("quality: bad value 'ultra'"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseKnob("light-zones=nan"); }).find("light-zones"), std::string::npos);
}

TEST(TradeoffKnobs, LadderIsTheGridWithTheFirstKnobSlowest) {
  auto points = ladderPoints({parseKnob("spp=1,4"), parseKnob("max-depth=2,3,5")});
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0], (LadderPoint{"1", "2"}));
  EXPECT_EQ(points[2], (LadderPoint{"1", "5"}));
  EXPECT_EQ(points[3], (LadderPoint{"4", "2"}));
  EXPECT_EQ(ladderPoints({}).size(), 1u);
  EXPECT_NE(errorOf([] {
              ladderPoints({parseKnob("spp=1"), parseKnob("spp=2")});
            }).find("spp: given twice"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              ladderPoints({parseKnob("spp=1,2,3"), parseKnob("max-depth=1,2")}, 5);
            }).find("more than 5 points"),
            std::string::npos);
}

TEST(TradeoffKnobs, ApplyingAKnobSetsTheSceneField) {
  v1::Scene scene = parseScene(R"(
    camera { position { x: 0 y: 1 z: -4 } look_at { x: 0 y: 0 z: 0 } fov_degrees: 40 width: 8
             height: 8 }
    lights { name: "a" zones: 16 rect { corner { x: 0 y: 1 z: 0 } edge1 { x: 1 y: 0 z: 0 }
             edge2 { x: 0 y: 0 z: 1 } radiance { r: 1 g: 1 b: 1 } } }
    lights { name: "b" rect { corner { x: 0 y: 1 z: 0 } edge1 { x: 1 y: 0 z: 0 }
             edge2 { x: 0 y: 0 z: 1 } radiance { r: 1 g: 1 b: 1 } } })",
                               "knob scene");
  applyKnob("light-zones", "4", scene);
  EXPECT_EQ(scene.lights(0).zones(), 4u);  // its own count is replaced
  EXPECT_EQ(scene.lights(1).zones(), 0u);  // still takes the render default
  EXPECT_EQ(effectiveSettings(scene).lightZones, 4u);
  applyKnob("spp", "9", scene);
  applyKnob("max-depth", "3", scene);
  applyKnob("adaptive-threshold", "0.05", scene);
  applyKnob("patch-size", "0.25", scene);
  applyKnob("shooting-threshold", "0.02", scene);
  applyKnob("hemicube-resolution", "64", scene);
  applyKnob("integrator", "hybrid", scene);
  auto s = effectiveSettings(scene);
  EXPECT_EQ(s.samplesPerPixel, 9u);
  EXPECT_EQ(s.maxDepth, 3u);
  EXPECT_DOUBLE_EQ(s.adaptiveThreshold, 0.05);
  EXPECT_DOUBLE_EQ(scene.render().radiosity().patch_size(), 0.25);
  EXPECT_DOUBLE_EQ(scene.render().radiosity().shooting_threshold(), 0.02);
  EXPECT_EQ(scene.render().radiosity().hemicube_resolution(), 64u);
  EXPECT_EQ(scene.render().integrator(), v1::INTEGRATOR_HYBRID);
  applyKnob("quality", "final", scene);  // a whole preset
  EXPECT_EQ(effectiveSettings(scene).samplesPerPixel, qualityPreset("final").samplesPerPixel);
  EXPECT_EQ(scene.render().radiosity().hemicube_resolution(),
            qualityPreset("final").hemicubeResolution);
}

}  // namespace
}  // namespace tessera::node
