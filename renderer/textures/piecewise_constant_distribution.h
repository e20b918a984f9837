#pragma once
// Piecewise-constant probability densities on [0, 1] and [0, 1]^2, sampled by inverting their
// cumulative distributions (pbrt's Distribution1D/2D). The 2-D one is a marginal over rows
// times a conditional along each row, as importance sampling of an environment map needs.
#include <Imath/ImathVec.h>

#include <cstddef>
#include <vector>

namespace tessera::textures {

class PiecewiseConstant1D {
 public:
  // `weights` >= 0; an all-zero function becomes uniform (so sampling never fails).
  explicit PiecewiseConstant1D(std::vector<float> weights);

  // x in [0, 1) with density pdf(x); `cell` receives the cell index.
  float sample(float u, float* density, size_t* cell) const;
  float pdf(float x) const;
  size_t size() const { return function_.size(); }
  // Integral of the (unnormalised) weights over [0, 1].
  double integral() const { return integral_; }

 private:
  std::vector<float> function_;
  std::vector<double> cdf_;  // size + 1 entries, cdf_[0] = 0, cdf_.back() = 1
  double integral_ = 0.0;
};

class PiecewiseConstant2D {
 public:
  // weights[row * width + column]; x follows columns, y follows rows.
  PiecewiseConstant2D(const std::vector<float>& weights, size_t width, size_t height);

  // (x, y) in [0, 1)^2 with density *density with respect to area in [0, 1]^2.
  Imath::V2f sample(const Imath::V2f& u, float* density) const;
  float pdf(const Imath::V2f& p) const;

 private:
  std::vector<PiecewiseConstant1D> rows_;
  PiecewiseConstant1D marginal_;
};

}  // namespace tessera::textures
