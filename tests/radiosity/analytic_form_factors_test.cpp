// The closed forms used as references, checked against the issue's numbers and against
// reciprocity and limits that any correct formula must satisfy.
#include "analytic_form_factors.h"

#include <gtest/gtest.h>

namespace tessera::radiosity::testing {
namespace {

TEST(AnalyticFormFactors, MatchTheIssueNumbers) {
  EXPECT_NEAR(coaxialDisks(0.1, 0.2, 0.5), 0.1339, 5e-5);
  EXPECT_NEAR(perpendicularRectangles(1.0, 1.0, 1.0), 0.2000, 5e-5);
  EXPECT_NEAR(opposedRectangles(1.0, 1.0, 1.0), 0.1998, 5e-5);
}

TEST(AnalyticFormFactors, AreReciprocal) {
  // A1 F12 = A2 F21.
  EXPECT_NEAR(0.01 * coaxialDisks(0.1, 0.2, 0.5), 0.04 * coaxialDisks(0.2, 0.1, 0.5), 1e-12);
  EXPECT_NEAR(2.0 * perpendicularRectangles(1.0, 2.0, 3.0),
              3.0 * perpendicularRectangles(1.0, 3.0, 2.0), 1e-12);
}

TEST(AnalyticFormFactors, HaveTheRightLimits) {
  // A tiny disk under a huge one sees it all; far apart, F -> A2 / (pi h^2).
  EXPECT_NEAR(coaxialDisks(0.001, 1000.0, 1.0), 1.0, 1e-5);
  EXPECT_NEAR(opposedRectangles(1.0, 1.0, 100.0), 1.0 / (std::numbers::pi * 1e4), 1e-8);
}

TEST(AnalyticFormFactors, RowsOfABoxSumToOne) {
  // The face a x b at z = 0 of an a x b x c box sees the opposite face and four walls.
  const double a = 1.0, b = 2.0, c = 3.0;
  const double sum = opposedRectangles(a, b, c) + 2.0 * perpendicularRectangles(a, b, c) +
                     2.0 * perpendicularRectangles(b, a, c);
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(opposedRectangles(1, 1, 1) + 4.0 * perpendicularRectangles(1, 1, 1), 1.0, 1e-12);
}

}  // namespace
}  // namespace tessera::radiosity::testing
