// The Pareto front and the cheapest point reaching an error, on hand-made points.
#include "node/tradeoff/pareto_front.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera::node {
namespace {

TEST(ParetoFront, KeepsOnlyUndominatedPointsSortedByCost) {
  // 0 (1, 0.5) front; 1 (2, 0.6) dominated by 0; 2 (3, 0.1) front; 3 (0.5, 0.9) front;
  // 4 (3, 0.2) dominated by 2 (same cost, worse); 5 (10, 0.1) dominated by 2 (same error,
  // costlier); 6 (12, 0.01) front.
  std::vector<CostError> points = {{1, 0.5}, {2, 0.6},  {3, 0.1},  {0.5, 0.9},
                                   {3, 0.2}, {10, 0.1}, {12, 0.01}};
  EXPECT_EQ(paretoFront(points), (std::vector<size_t>{3, 0, 2, 6}));
}

TEST(ParetoFront, FrontPointsAreMutuallyUndominatedAndEveryOtherPointIsDominated) {
  std::vector<CostError> points;
  for (int i = 0; i < 40; ++i)  // a deterministic scatter
    points.push_back({1.0 + (i * 37 % 17), 0.01 + (i * 53 % 23) / 10.0});
  auto front = paretoFront(points);
  auto dominates = [](const CostError& a, const CostError& b) {
    return a.cost <= b.cost && a.error <= b.error && (a.cost < b.cost || a.error < b.error);
  };
  for (size_t i = 0; i < points.size(); ++i) {
    bool inFront = std::find(front.begin(), front.end(), i) != front.end();
    bool dominated = false;
    for (size_t j = 0; j < points.size(); ++j) dominated |= dominates(points[j], points[i]);
    if (inFront) {
      EXPECT_FALSE(dominated) << i;
    } else {  // a point off the front is dominated, or duplicates a front point
      bool duplicate = false;
      for (size_t f : front)
        duplicate |= points[f].cost == points[i].cost && points[f].error == points[i].error;
      EXPECT_TRUE(dominated || duplicate) << i;
    }
  }
  for (size_t k = 1; k < front.size(); ++k) {
    EXPECT_LT(points[front[k - 1]].cost, points[front[k]].cost);
    EXPECT_GT(points[front[k - 1]].error, points[front[k]].error);
  }
}

TEST(ParetoFront, DuplicatesKeepTheFirstAndNonFiniteAreLeftOut) {
  std::vector<CostError> points = {{NAN, 0.001}, {2, 0.5}, {2, 0.5}, {1, INFINITY}, {4, 0.1}};
  EXPECT_EQ(paretoFront(points), (std::vector<size_t>{1, 4}));
  EXPECT_TRUE(paretoFront({}).empty());
}

TEST(CheapestReaching, PicksTheFastestPointAtOrBelowTheTarget) {
  std::vector<CostError> points = {{5, 0.01}, {1, 0.3}, {3, 0.05}, {2, 0.05}};
  EXPECT_EQ(cheapestReaching(points, 0.05), 3u);
  EXPECT_EQ(cheapestReaching(points, 0.3), 1u);
  EXPECT_EQ(cheapestReaching(points, 0.01), 0u);
  EXPECT_FALSE(cheapestReaching(points, 0.001).has_value());
}

}  // namespace
}  // namespace tessera::node
