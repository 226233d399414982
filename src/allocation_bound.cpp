#include "allocation_bound.h"

#include <cmath>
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

double debiased_allocation_ratio(const SeedSpread& first, const SeedSpread& second, double alpha) {
  SeedSpread both = first;
  both.merge(second);
  const double together = best_allocation_ratio(both.variances(), alpha);
  const double apart =
      0.5 * (best_allocation_ratio(first.variances(), alpha) + best_allocation_ratio(second.variances(), alpha));
  // bias(k) = c / (k - 1): together = r + c / (k - 1), apart = r + c * mean(1 / (k_i - 1)).
  const double bias_together = 1.0 / (both.renders() - 1);
  const double bias_apart = 0.5 * (1.0 / (first.renders() - 1) + 1.0 / (second.renders() - 1));
  return together - (apart - together) * bias_together / (bias_apart - bias_together);
}

}  // namespace pmj
