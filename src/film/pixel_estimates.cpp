#include "film/pixel_estimates.h"

#include <limits>

namespace pmj {

namespace {

constexpr double unknown = std::numeric_limits<double>::infinity();

glm::dvec3 class_variance(const PixelSums& p) {
  const double na = p.count[0], nb = p.count[1];
  if (na == 0 || nb == 0) return glm::dvec3(unknown);
  glm::dvec3 d = p.class_mean(0) - p.class_mean(1);
  return d * d * (na * nb / ((na + nb) * (na + nb)));
}

glm::dvec3 sample_variance(const PixelSums& p) {
  const double n = p.samples();
  if (n < 2) return glm::dvec3(unknown);
  glm::dvec3 m = p.mean();
  // Clamped: cancellation can leave a constant pixel's sum a hair negative.
  return glm::max(p.squares() - n * m * m, glm::dvec3(0.0)) / (n - 1);
}

}  // namespace

PixelEstimates pixel_estimates(const Film& film) {
  PixelEstimates e;
  e.width = film.width, e.height = film.height;
  for (const PixelSums& p : film.pixels) {
    e.mean.push_back(p.mean());
    e.variance.push_back(class_variance(p));
    e.sample_variance.push_back(sample_variance(p));
    e.samples.push_back(p.samples());
  }
  return e;
}

}  // namespace pmj
