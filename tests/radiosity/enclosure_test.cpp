// Form factors in a closed enclosure: every row sums to 1 (all the power leaving a patch lands
// somewhere inside), reciprocity A_i F_ij = A_j F_ji holds, and both stay true for tiny and huge
// scenes (scale 1e-3 and 1e5), where fixed epsilons would break them.
#include <gtest/gtest.h>

#include <cmath>

#include "analytic_form_factors.h"
#include "test_scenes.h"

namespace tessera::radiosity::testing {
namespace {

RadiositySettings enclosureSettings(FormFactorMethod method, float scale) {
  RadiositySettings s;
  s.method = method;
  s.patchSize = 0.36 * scale;  // 4 divisions per triangle, 192 patches
  s.hemicubeResolution = 64;
  s.raySamples = 16;
  return s;
}

void expectRowsSumToOne(FormFactorMethod method, float scale) {
  PatchedScene scene(closedBox(scale, Imath::C3f(0.5f)), enclosureSettings(method, scale));
  ASSERT_EQ(scene.mesh.patches.size(), 192u);
  FormFactorRow row;
  double worst = 0.0;
  for (size_t i = 0; i < scene.mesh.patches.size(); ++i) {
    scene.calculator->computeRow(static_cast<int>(i), row);
    double sum = 0.0;
    for (float f : row.toPatch) {
      ASSERT_TRUE(std::isfinite(f));
      ASSERT_GE(f, 0.0f);
      sum += f;
    }
    worst = std::max(worst, std::abs(sum - 1.0));
  }
  EXPECT_LT(worst, 0.01) << toString(method) << " at scale " << scale;
}

TEST(Enclosure, HemicubeRowsSumToOne) {
  for (float scale : {1.0f, 1e-3f, 1e5f}) expectRowsSumToOne(FormFactorMethod::kHemicube, scale);
}

TEST(Enclosure, RayCastRowsSumToOne) {
  for (float scale : {1.0f, 1e-3f, 1e5f}) expectRowsSumToOne(FormFactorMethod::kRayCast, scale);
}

// Face-to-face: A_i F_ij and A_j F_ji for every pair of the six faces, within 2%.
void expectReciprocity(FormFactorMethod method, float scale) {
  PatchedScene scene(closedBox(scale, Imath::C3f(0.5f)), enclosureSettings(method, scale));
  const auto faceF = scene.surfaceMatrix(6);
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b)
      EXPECT_NEAR(faceF[a][b] / faceF[b][a], 1.0, 0.02)
          << toString(method) << " faces " << a << " and " << b << " at scale " << scale;
}

TEST(Enclosure, ReciprocityBetweenFaces) {
  for (FormFactorMethod method : {FormFactorMethod::kHemicube, FormFactorMethod::kRayCast})
    for (float scale : {1.0f, 1e-3f, 1e5f}) expectReciprocity(method, scale);
}

// Patch to patch, ray casting, for pairs on opposite faces (well separated, so the receiver's
// centre stands for the receiver): A_i F_ij = A_j F_ji within 2%. The hemicube point-samples
// each pair with a few hundred pixels, so single pairs alias by several percent; its reciprocity
// holds for surfaces (above), which is what shading sees.
TEST(Enclosure, RayCastReciprocityBetweenPatches) {
  RadiositySettings s = enclosureSettings(FormFactorMethod::kRayCast, 1.0f);
  PatchedScene scene(closedBox(1.0f, Imath::C3f(0.5f)), s);
  const size_t n = scene.mesh.patches.size();
  std::vector<FormFactorRow> rows(n);
  for (size_t i = 0; i < n; ++i) scene.calculator->computeRow(static_cast<int>(i), rows[i]);
  int checked = 0;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const Patch& a = scene.mesh.patches[i];
      const Patch& b = scene.mesh.patches[j];
      if (a.normal.dot(b.normal) > -0.999f) continue;
      const double ij = a.area * rows[i].toPatch[j];
      const double ji = b.area * rows[j].toPatch[i];
      ASSERT_GT(ji, 0.0);
      EXPECT_NEAR(ij / ji, 1.0, 0.02) << "patches " << i << ", " << j;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 * 32 * 32);
}

// The analytic opposed-squares value survives scaling the scene by 1e-3 and 1e5.
TEST(Enclosure, FormFactorsDoNotDependOnScale) {
  for (FormFactorMethod method : {FormFactorMethod::kHemicube, FormFactorMethod::kRayCast}) {
    for (float scale : {1e-3f, 1.0f, 1e5f}) {
      RadiositySettings s;
      s.method = method;
      s.patchSize = 0.2 * scale;
      s.hemicubeResolution = 64;
      const Imath::V3f X(scale, 0, 0), Y(0, scale, 0), Z(0, 0, scale);
      PatchedScene scene({quad(Imath::V3f(0.0f), X, Y), quad(Z, Y, X)}, s);
      const double f = scene.surfaceFormFactor(0, 1);
      EXPECT_NEAR(f / opposedRectangles(1, 1, 1), 1.0, 0.02)
          << toString(method) << " at scale " << scale;
    }
  }
}

}  // namespace
}  // namespace tessera::radiosity::testing
