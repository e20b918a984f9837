#include "renderer/textures/piecewise_constant_distribution.h"

#include <algorithm>
#include <cmath>

namespace tessera::textures {

PiecewiseConstant1D::PiecewiseConstant1D(std::vector<float> weights)
    : function_(std::move(weights)) {
  if (function_.empty()) function_.push_back(0.0f);
  const size_t n = function_.size();
  cdf_.assign(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i)
    cdf_[i + 1] = cdf_[i] + std::max(0.0f, function_[i]) / static_cast<double>(n);
  integral_ = cdf_[n];
  if (!(integral_ > 0.0)) {
    std::fill(function_.begin(), function_.end(), 1.0f);
    for (size_t i = 0; i <= n; ++i) cdf_[i] = static_cast<double>(i) / static_cast<double>(n);
    integral_ = 0.0;  // still reports the true (zero) integral of the input
    return;
  }
  for (size_t i = 1; i <= n; ++i) cdf_[i] /= integral_;
  cdf_[n] = 1.0;
}

float PiecewiseConstant1D::pdf(float x) const {
  if (x < 0.0f || x > 1.0f) return 0.0f;
  const size_t n = function_.size();
  const size_t cell = std::min(n - 1, static_cast<size_t>(x * static_cast<float>(n)));
  return static_cast<float>((cdf_[cell + 1] - cdf_[cell]) * static_cast<double>(n));
}

float PiecewiseConstant1D::sample(float u, float* density, size_t* cellOut) const {
  const size_t n = function_.size();
  // First cdf entry > u, minus one: the cell whose cdf range holds u (empty cells are skipped).
  const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), static_cast<double>(u));
  size_t cell = static_cast<size_t>(std::max<std::ptrdiff_t>(0, (it - cdf_.begin()) - 1));
  cell = std::min(cell, n - 1);
  const double width = cdf_[cell + 1] - cdf_[cell];
  double offset = width > 0.0 ? (static_cast<double>(u) - cdf_[cell]) / width : 0.5;
  offset = std::clamp(offset, 0.0, 1.0);
  if (density) *density = static_cast<float>(width * static_cast<double>(n));
  if (cellOut) *cellOut = cell;
  const float x = static_cast<float>((static_cast<double>(cell) + offset) / static_cast<double>(n));
  return std::min(x, std::nextafter(1.0f, 0.0f));
}

namespace {
std::vector<float> rowIntegrals(const std::vector<float>& weights, size_t width, size_t height) {
  std::vector<float> result(height, 0.0f);
  for (size_t y = 0; y < height; ++y) {
    double sum = 0.0;
    for (size_t x = 0; x < width; ++x) sum += std::max(0.0f, weights[y * width + x]);
    result[y] = static_cast<float>(sum / static_cast<double>(width));
  }
  return result;
}
}  // namespace

PiecewiseConstant2D::PiecewiseConstant2D(const std::vector<float>& weights, size_t width,
                                         size_t height)
    : marginal_(rowIntegrals(weights, width, height)) {
  rows_.reserve(height);
  for (size_t y = 0; y < height; ++y)
    rows_.emplace_back(
        std::vector<float>(weights.begin() + static_cast<std::ptrdiff_t>(y * width),
                           weights.begin() + static_cast<std::ptrdiff_t>((y + 1) * width)));
}

Imath::V2f PiecewiseConstant2D::sample(const Imath::V2f& u, float* density) const {
  float marginalDensity = 0.0f, conditionalDensity = 0.0f;
  size_t row = 0;
  const float y = marginal_.sample(u.y, &marginalDensity, &row);
  const float x = rows_[row].sample(u.x, &conditionalDensity, nullptr);
  if (density) *density = marginalDensity * conditionalDensity;
  return {x, y};
}

float PiecewiseConstant2D::pdf(const Imath::V2f& p) const {
  if (p.x < 0.0f || p.x > 1.0f || p.y < 0.0f || p.y > 1.0f) return 0.0f;
  const size_t height = rows_.size();
  const size_t row = std::min(height - 1, static_cast<size_t>(p.y * static_cast<float>(height)));
  return marginal_.pdf(p.y) * rows_[row].pdf(p.x);
}

}  // namespace tessera::textures
