#include "analysis/convergence.h"

#include <cmath>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "samplers/hash.h"

namespace pmj {

namespace {

template <class SampleAt>
std::vector<double> trial_errors(SampleAt sample_at, const Integrand& f, uint32_t max_n,
                                 uint32_t step) {
  std::vector<double> errors;
  errors.reserve(max_n / step);
  double sum = 0.0;
  for (uint32_t i = 0; i < max_n; ++i) {
    Point2 p = sample_at(i);
    sum += f.f(p.x, p.y);
    if ((i + 1) % step == 0) errors.push_back(std::abs(sum / (i + 1) - f.reference));
  }
  return errors;
}

ConvergenceTable empty_table(uint32_t max_n, uint32_t trials, uint32_t step) {
  if (step == 0 || max_n < step) throw std::invalid_argument("count must be at least the step");
  ConvergenceTable table;
  for (uint32_t n = step; n <= max_n; n += step) table.n.push_back(n);
  table.errors.resize(trials);
  return table;
}

double fit_slope(const std::vector<uint32_t>& ns, const std::vector<double>& mean, uint32_t lo,
                 uint32_t hi) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int count = 0;
  for (size_t r = 0; r < ns.size(); ++r) {
    uint32_t n = ns[r];
    if (n < lo || n > hi || (n & (n - 1)) != 0) continue;
    double x = std::log(double(n)), y = std::log(mean[r]);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++count;
  }
  if (count < 2) throw std::invalid_argument("a slope needs two powers of two in range");
  return (count * sxy - sx * sy) / (count * sxx - sx * sx);
}

}  // namespace

std::vector<double> ConvergenceTable::mean_errors() const {
  std::vector<double> mean(n.size(), 0.0);
  for (const auto& trial : errors)
    for (size_t r = 0; r < n.size(); ++r) mean[r] += trial[r];
  for (double& m : mean) m /= double(errors.size());
  return mean;
}

double ConvergenceTable::slope(uint32_t lo, uint32_t hi) const {
  return fit_slope(n, mean_errors(), lo, hi);
}

double ConvergenceTable::slope_bootstrap_sd(uint32_t lo, uint32_t hi, int resamples,
                                            uint64_t seed) const {
  SplitMix64 rng(seed);
  double sum = 0, sum2 = 0;
  std::vector<double> mean(n.size());
  for (int b = 0; b < resamples; ++b) {
    std::fill(mean.begin(), mean.end(), 0.0);
    for (size_t t = 0; t < errors.size(); ++t) {
      const auto& trial = errors[rng.below(uint32_t(errors.size()))];
      for (size_t r = 0; r < n.size(); ++r) mean[r] += trial[r];
    }
    double s = fit_slope(n, mean, lo, hi);  // a common factor does not change the slope
    sum += s, sum2 += s * s;
  }
  double m = sum / resamples;
  return std::sqrt(std::max(0.0, sum2 / resamples - m * m));
}

ConvergenceTable measure_convergence(const Sequence& sequence, const Integrand& f,
                                     uint32_t max_n, uint32_t trials, uint32_t step) {
  ConvergenceTable table = empty_table(max_n, trials, step);
  std::visit(
      [&](const auto& seq) {
        tbb::parallel_for(uint32_t(0), trials, [&](uint32_t t) {
          auto pattern = seq.pattern(t, 0);
          table.errors[t] =
              trial_errors([&](uint32_t i) { return pattern.sample(i); }, f, max_n, step);
        });
      },
      sequence);
  return table;
}

ConvergenceTable measure_convergence(std::span<const std::vector<Point2>> trials,
                                     const Integrand& f, uint32_t step) {
  if (trials.empty()) throw std::invalid_argument("no point sets to integrate");
  uint32_t max_n = uint32_t(trials.front().size());
  ConvergenceTable table = empty_table(max_n, uint32_t(trials.size()), step);
  for (size_t t = 0; t < trials.size(); ++t) {
    if (trials[t].size() != max_n)
      throw std::invalid_argument("point set " + std::to_string(t + 1) + " has " +
                                  std::to_string(trials[t].size()) + " points, the first has " +
                                  std::to_string(max_n));
    table.errors[t] = trial_errors([&](uint32_t i) { return trials[t][i]; }, f, max_n, step);
  }
  return table;
}

}  // namespace pmj
