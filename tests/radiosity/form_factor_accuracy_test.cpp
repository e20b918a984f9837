// Hemicube and ray-cast form factors against the closed forms of the issue: coaxial disks
// (0.1, 0.2, h 0.5) -> 0.1339, perpendicular unit squares with a common edge -> 0.2000, opposed
// unit squares at unit distance -> 0.1998. The error must fall as the hemicube resolution or the
// ray samples rise, and be below 2% at the default settings.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "analytic_form_factors.h"
#include "test_scenes.h"

namespace tessera::radiosity::testing {
namespace {

struct Configuration {
  std::string name;
  std::vector<RadiositySurface> surfaces;
  double exact;
};

Configuration disks() {
  return {"coaxial disks",
          {disk({0, 0, 0}, {0, 0, 1}, 0.1, 48), disk({0, 0, 0.5f}, {0, 0, -1}, 0.2, 48)},
          coaxialDisks(0.1, 0.2, 0.5)};
}

Configuration perpendicularSquares() {
  return {"perpendicular squares",
          {quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), quad({0, 0, 0}, {0, 1, 0}, {0, 0, 1})},
          perpendicularRectangles(1, 1, 1)};
}

Configuration opposedSquares() {
  return {"opposed squares",
          {quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), quad({0, 0, 1}, {0, 1, 0}, {1, 0, 0})},
          opposedRectangles(1, 1, 1)};
}

// The issue asks for 2% at the default settings; they are better than 0.1%, and we hold 0.5%.
constexpr double kDefaultBound = 0.005;

double relativeError(const Configuration& c, const RadiositySettings& settings) {
  PatchedScene scene(c.surfaces, settings);
  return std::abs(scene.surfaceFormFactor(0, 1) - c.exact) / c.exact;
}

// Errors at rising `knob` values must fall (within a small slack for aliasing noise between
// neighbouring settings) and the finest must be well below the coarsest.
void expectErrorFalls(const Configuration& c, RadiositySettings settings,
                      const std::vector<int>& values,
                      const std::function<void(RadiositySettings&, int)>& set) {
  std::vector<double> errors;
  for (int v : values) {
    set(settings, v);
    errors.push_back(relativeError(c, settings));
  }
  for (size_t k = 1; k < errors.size(); ++k)
    EXPECT_LT(errors[k], errors[k - 1] + 1e-3) << c.name << " at " << values[k];
  EXPECT_LT(errors.back(), 0.5 * errors.front()) << c.name;
}

TEST(HemicubeAccuracy, ErrorFallsWithResolution) {
  RadiositySettings settings;
  settings.patchSize = 0.1;
  settings.hemicubeOrigins = 1;  // one hemicube of exactly the resolution under test
  for (const Configuration& c : {disks(), perpendicularSquares(), opposedSquares()})
    expectErrorFalls(c, settings, {4, 16, 64},
                     [](RadiositySettings& s, int v) { s.hemicubeResolution = v; });
}

TEST(HemicubeAccuracy, BelowTwoPercentAtDefaults) {
  const RadiositySettings defaults;
  for (const Configuration& c : {disks(), perpendicularSquares(), opposedSquares()})
    EXPECT_LT(relativeError(c, defaults), kDefaultBound) << c.name;
}

TEST(RayCastAccuracy, ErrorFallsWithSamples) {
  RadiositySettings settings;
  settings.method = FormFactorMethod::kRayCast;
  settings.patchSize = 0.5;
  // Where the source samples limit the accuracy (a common edge, a small source), more samples
  // must help at every step. Opposed squares are limited by the receiver mesh already at one
  // sample (1% at this coarse patch size), so there the error need only stay small.
  for (const Configuration& c : {perpendicularSquares(), disks()}) {
    double previous = 1.0;
    for (int samples : {1, 4, 16, 64}) {
      settings.raySamples = samples;
      const double error = relativeError(c, settings);
      EXPECT_LT(error, previous) << c.name << " at " << samples << " samples";
      previous = error;
    }
  }
  for (int samples : {1, 4, 16}) {
    settings.raySamples = samples;
    EXPECT_LT(relativeError(opposedSquares(), settings), 0.02) << samples << " samples";
  }
}

TEST(RayCastAccuracy, BelowTwoPercentAtDefaults) {
  RadiositySettings defaults;
  defaults.method = FormFactorMethod::kRayCast;
  for (const Configuration& c : {disks(), perpendicularSquares(), opposedSquares()})
    EXPECT_LT(relativeError(c, defaults), kDefaultBound) << c.name;
}

// A sanity check that the error metric can fail: a wrong geometry is far off.
TEST(HemicubeAccuracy, DetectsAWrongDistance) {
  Configuration c = opposedSquares();
  c.surfaces[1] = quad({0, 0, 2}, {0, 1, 0}, {1, 0, 0});
  EXPECT_GT(relativeError(c, RadiositySettings{}), 0.5);
}

}  // namespace
}  // namespace tessera::radiosity::testing
