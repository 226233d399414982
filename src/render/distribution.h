// Piecewise-constant densities over [0,1) and [0,1)^2, sampled by inverting their
// cumulative distributions. Inversion is monotone and continuous within each piece, so the
// strata of a sample pattern stay strata after the warp: a sequence's stratification reaches
// whatever the distribution stands for (an environment map's texels, for one).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "samplers/point.h"

namespace pmj {

// A density proportional to n non-negative values on n equal pieces of [0,1). All zero:
// uniform.
class Distribution1D {
 public:
  explicit Distribution1D(std::span<const float> values);

  // The sum of the values over n: the integral of the unnormalised function.
  double integral() const { return integral_; }
  // The point for u in [0,1), below 1, and the piece it lies in.
  float sample(float u, size_t& piece) const;
  // The density on `piece`.
  float pdf(size_t piece) const { return float(values_[piece] / integral_); }

 private:
  std::vector<double> values_;
  std::vector<double> cdf_;  // size() + 1 entries, 0 to 1
  double integral_;
};

// A density on [0,1)^2 proportional to a width x height grid of values (row-major, row 0 at
// y in [0, 1/height)): y from the rows' marginal, then x from the row's conditional.
class Distribution2D {
 public:
  Distribution2D(std::span<const float> values, size_t width, size_t height);

  // u.y picks the row, u.x the point within it; `pdf` receives the density at the point.
  Point2 sample(Point2 u, float& pdf) const;
  float pdf(Point2 p) const;

 private:
  size_t width_, height_;
  std::vector<Distribution1D> rows_;
  Distribution1D marginal_;
};

}  // namespace pmj
