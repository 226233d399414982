#include "analysis/allocation_bound.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace pmj {

double best_allocation_ratio(std::span<const double> variances, double alpha) {
  const double exponent = 1.0 / (2.0 * alpha + 1.0);
  double weight_sum = 0, total = 0;
  for (double v : variances) {
    weight_sum += std::pow(v, exponent);
    total += v;
  }
  if (!(total > 0)) return 1.0;  // nothing to reallocate
  const double mean_weight = weight_sum / double(variances.size());
  double best = 0;
  for (double v : variances)
    if (v > 0) best += v * std::pow(std::pow(v, exponent) / mean_weight, -2.0 * alpha);
  return std::sqrt(best / total);
}

void SeedSpread::add(const Film& film) {
  if (film.pixels.size() != sum_.size()) throw std::invalid_argument("SeedSpread: the film's size differs");
  for (size_t i = 0; i < sum_.size(); ++i) {
    const glm::dvec3 m = film.pixels[i].mean();
    sum_[i] += m;
    sum_squares_[i] += m * m;
  }
  ++renders_;
}

void SeedSpread::merge(const SeedSpread& other) {
  if (other.sum_.size() != sum_.size()) throw std::invalid_argument("SeedSpread: the other's size differs");
  for (size_t i = 0; i < sum_.size(); ++i) {
    sum_[i] += other.sum_[i];
    sum_squares_[i] += other.sum_squares_[i];
  }
  renders_ += other.renders_;
}

std::vector<double> SeedSpread::variances() const {
  if (renders_ < 2) throw std::logic_error("SeedSpread: a variance needs two renders");
  const double k = renders_;
  std::vector<double> v(sum_.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const glm::dvec3 spread = glm::max(glm::dvec3(0.0), (sum_squares_[i] - sum_[i] * sum_[i] / k) / (k - 1));
    v[i] = spread.x + spread.y + spread.z;
  }
  return v;
}

double debiased_ratio(double together, double apart, int k_first, int k_second) {
  // bias(k) = c / (k - 1): together = r + c / (k - 1), apart = r + c * mean(1 / (k_i - 1)).
  const double bias_together = 1.0 / (k_first + k_second - 1);
  const double bias_apart = 0.5 * (1.0 / (k_first - 1) + 1.0 / (k_second - 1));
  return together - (apart - together) * bias_together / (bias_apart - bias_together);
}

double debiased_allocation_ratio(const SeedSpread& first, const SeedSpread& second, double alpha) {
  SeedSpread both = first;
  both.merge(second);
  const double apart =
      0.5 * (best_allocation_ratio(first.variances(), alpha) + best_allocation_ratio(second.variances(), alpha));
  return debiased_ratio(best_allocation_ratio(both.variances(), alpha), apart, first.renders(), second.renders());
}

double measured_allocation_ratio(std::span<const std::vector<double>> variances, std::span<const uint32_t> counts,
                                 size_t at) {
  if (variances.size() != counts.size() || at >= counts.size())
    throw std::invalid_argument("measured_allocation_ratio: a variance per count, and `at` among them");
  if (std::adjacent_find(counts.begin(), counts.end(), std::greater_equal<>()) != counts.end())
    throw std::invalid_argument("measured_allocation_ratio: counts strictly ascending");
  const size_t pixels = variances[0].size();
  // Every pixel starts at the smallest count. Each step along its hull buys a fall in variance
  // for more samples; the hull's steps buy less and less, so taking every pixel's steps in one
  // order of falling price per sample takes each pixel's in its own order.
  struct Step {
    double samples, fall;
  };
  std::vector<Step> steps;
  std::vector<size_t> hull;
  double total = 0, uniform = 0;
  for (size_t i = 0; i < pixels; ++i) {
    total += variances[0][i];
    uniform += variances[at][i];
    hull.assign(1, 0);
    for (size_t k = 1; k < counts.size(); ++k) {
      if (!(variances[k][i] < variances[hull.back()][i])) continue;  // no lower: never worth its samples
      auto below = [&](size_t a, size_t b, size_t c) {  // b on or above the chord from a to c
        return (variances[b][i] - variances[a][i]) * double(counts[c] - counts[a]) >=
               (variances[c][i] - variances[a][i]) * double(counts[b] - counts[a]);
      };
      while (hull.size() >= 2 && below(hull[hull.size() - 2], hull.back(), k)) hull.pop_back();
      hull.push_back(k);
    }
    for (size_t h = 1; h < hull.size(); ++h)
      steps.push_back({double(counts[hull[h]] - counts[hull[h - 1]]), variances[hull[h - 1]][i] - variances[hull[h]][i]});
  }
  if (!(uniform > 0)) return 1.0;
  std::sort(steps.begin(), steps.end(),
            [](const Step& a, const Step& b) { return a.fall * b.samples > b.fall * a.samples; });
  double budget = double(counts[at] - counts[0]) * double(pixels);
  for (const Step& s : steps) {
    if (budget <= 0) break;
    const double share = std::min(1.0, budget / s.samples);
    total -= share * s.fall;
    budget -= share * s.samples;
  }
  return std::sqrt(std::max(0.0, total) / uniform);
}

}  // namespace pmj
