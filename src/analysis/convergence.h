// The funcsamp2D experiment: the mean absolute integration error over many independent
// patterns, read every `step` samples, and the log-log slope of its decay.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "analysis/integrands.h"
#include "samplers/point.h"
#include "samplers/sequence.h"

namespace pmj {

struct ConvergenceTable {
  std::vector<uint32_t> n;                  // sample counts at which the error was read
  std::vector<std::vector<double>> errors;  // errors[trial][row] = |estimate - reference|

  std::vector<double> mean_errors() const;
  // Least-squares slope of log(mean error) against log(n) over the powers of two in
  // [lo, hi]. A fit that ends where a net is complete cannot see a wrong order, so callers
  // keep hi below the largest n.
  double slope(uint32_t lo, uint32_t hi) const;
  // The standard deviation of that slope over `resamples` bootstrap resamplings of trials.
  double slope_bootstrap_sd(uint32_t lo, uint32_t hi, int resamples, uint64_t seed) const;
};

// Trial t integrates with pattern (domain t, dimension 0): the trials are the patterns the
// renderer gives different pixels.
ConvergenceTable measure_convergence(const Sequence& sequence, const Integrand& f,
                                     uint32_t max_n, uint32_t trials, uint32_t step);

// The same experiment on given point sets, one per trial (all of the same length).
ConvergenceTable measure_convergence(std::span<const std::vector<Point2>> trials,
                                     const Integrand& f, uint32_t step);

}  // namespace pmj
