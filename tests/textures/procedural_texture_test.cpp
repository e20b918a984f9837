// The procedural facade dispatches to the solids with the parameters it was given, keeps
// every weight in [0, 1], and rejects bad parameters naming the material; the mapping factory
// builds the asked-for projection or says what is wrong.
#include "renderer/textures/procedural_texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "renderer/textures/texture_error.h"
#include "renderer/textures/texture_mappings.h"
#include "tests/textures/test_random.h"

namespace tessera::textures {
namespace {

using testing::TestRandom;

TEST(ProceduralTexture, DispatchesToTheSolidTexturesWithTheirParameters) {
  ProceduralParameters p;
  p.kind = ProceduralKind::kWood;
  p.frequency = 5.0f;
  p.noiseAmplitude = 0.03f;
  p.seed = 4;
  const ProceduralTexture wood(p, "material 'oak' procedural");
  WoodParameters w;
  w.ringsPerUnit = 5.0f;
  w.noiseAmplitude = 0.03f;
  w.noiseFrequency = p.noiseFrequency;
  w.seed = 4;
  const WoodTexture reference(w);
  p.kind = ProceduralKind::kChecker2D;
  p.frequency = 2.0f;
  const ProceduralTexture checker(p, "material 'board' procedural");
  TestRandom random(1);
  for (int i = 0; i < 200; ++i) {
    const Imath::V3f point(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    const Imath::V2f st(random.uniform(-1, 1), random.uniform(-1, 1));
    ASSERT_EQ(wood.weight(point, st), reference.ringWeight(point));
    // The 2-D checker reads (s, t), not the point, and filters over the footprint.
    ASSERT_EQ(checker.weight(point, st), checker.weight(point * 2.0f, st));
    ASSERT_NEAR(checker.weight(point, st, {1.0f, 0.0f, 0.0f, 1.0f}), 0.5f, 1e-6f);
  }
}

TEST(ProceduralTexture, NoiseWeightsStayInTheUnitInterval) {
  for (ProceduralKind kind : {ProceduralKind::kFbm, ProceduralKind::kTurbulence,
                              ProceduralKind::kMarble, ProceduralKind::kChecker3D}) {
    ProceduralParameters p;
    p.kind = kind;
    p.noiseAmplitude = 3.0f;
    p.noiseFrequency = 4.0f;
    p.octaves = 6;
    const ProceduralTexture texture(p, "material 'x' procedural");
    TestRandom random(2);
    float lo = 1.0f, hi = 0.0f;
    for (int i = 0; i < 5000; ++i) {
      const float w = texture.weight(
          {random.uniform(-3, 3), random.uniform(-3, 3), random.uniform(-3, 3)}, {0, 0});
      ASSERT_GE(w, 0.0f);
      ASSERT_LE(w, 1.0f);
      lo = std::min(lo, w);
      hi = std::max(hi, w);
    }
    EXPECT_GT(hi - lo, 0.3f) << static_cast<int>(kind);  // not constant
  }
}

TEST(ProceduralTexture, RejectsBadParametersNamingTheMaterial) {
  ProceduralParameters p;
  p.kind = ProceduralKind::kMarble;
  p.frequency = 0.0f;
  try {
    ProceduralTexture(p, "material 'carrara' procedural");
    FAIL() << "expected TextureError";
  } catch (const TextureError& e) {
    EXPECT_NE(std::string(e.what()).find("material 'carrara' procedural: frequency must be > 0"),
              std::string::npos)
        << e.what();
  }
  p.frequency = 1.0f;
  p.octaves = 0;
  EXPECT_THROW(ProceduralTexture(p, "m"), TextureError);
}

TEST(TextureMappingFactory, BuildsTheProjectionOrExplainsTheProblem) {
  MappingParameters p;
  EXPECT_EQ(makeTextureMapping(p, "m"), nullptr);  // UV: the mesh's own coordinates
  p.kind = MappingKind::kCylindrical;
  p.radius = 2.0f;
  const auto cylinder = makeTextureMapping(p, "m");
  ASSERT_NE(cylinder, nullptr);
  const Imath::V3f q = cylinder->surfacePoint({std::numbers::pi_v<float> / 2, 1.0f});
  EXPECT_NEAR((q - Imath::V3f(0, 2, 1)).length(), 0.0f, 1e-6f);
  p.radius = 0.0f;
  try {
    makeTextureMapping(p, "material 'can' mapping");
    FAIL() << "expected TextureError";
  } catch (const TextureError& e) {
    EXPECT_NE(std::string(e.what()).find("material 'can' mapping: mapping radius must be > 0"),
              std::string::npos)
        << e.what();
  }
  p.kind = MappingKind::kPlanar;
  p.reference = p.axis;
  EXPECT_THROW(makeTextureMapping(p, "m"), TextureError);
  p.reference = {1, 0, 0};
  p.linear.uScale = 0.0f;
  EXPECT_THROW(makeTextureMapping(p, "m"), TextureError);
}

}  // namespace
}  // namespace tessera::textures
