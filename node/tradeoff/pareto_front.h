#pragma once
// The Pareto front of (cost, error) points: the settings no other setting beats on both.
#include <cstddef>
#include <optional>
#include <vector>

namespace tessera::node {

struct CostError {
  double cost = 0;   // e.g. wall seconds
  double error = 0;  // e.g. relative MSE
};

// Indices of the points that no other point dominates (another point is at most as costly and
// at most as wrong, and strictly better in one), sorted by rising cost. Of exact duplicates only
// the first is kept. Points with a non-finite cost or error are never on the front.
std::vector<size_t> paretoFront(const std::vector<CostError>& points);

// The cheapest point whose error is at most `target`, or nothing when none reaches it.
std::optional<size_t> cheapestReaching(const std::vector<CostError>& points, double target);

}  // namespace tessera::node
