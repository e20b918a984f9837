#include "node/tradeoff/pareto_front.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tessera::node {
namespace {
bool finite(const CostError& p) {
  return std::isfinite(p.cost) && std::isfinite(p.error);
}
}  // namespace

std::vector<size_t> paretoFront(const std::vector<CostError>& points) {
  std::vector<size_t> order;
  for (size_t i = 0; i < points.size(); ++i)
    if (finite(points[i])) order.push_back(i);
  // By cost, then error, then index: a sweep then keeps each point that lowers the best error.
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (points[a].cost != points[b].cost) return points[a].cost < points[b].cost;
    if (points[a].error != points[b].error) return points[a].error < points[b].error;
    return a < b;
  });
  std::vector<size_t> front;
  for (size_t i : order)
    if (front.empty() || points[i].error < points[front.back()].error) front.push_back(i);
  return front;
}

std::optional<size_t> cheapestReaching(const std::vector<CostError>& points, double target) {
  std::optional<size_t> best;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!finite(points[i]) || points[i].error > target) continue;
    if (!best || points[i].cost < points[*best].cost) best = i;
  }
  return best;
}

}  // namespace tessera::node
