// Each pixel's estimate, and two measures of its noise:
// - `variance`: the variance of the estimate, from the two sample classes. They are
//   independent estimates of the same pixel, so their difference measures the error of
//   their mean without any extra bookkeeping: one degree of freedom per pixel and channel,
//   and for stratified sequences a measure of their actual error, far below what
//   independent samples would give.
// - `sample_variance`: the variance of one sample, from the samples' spread. It is a
//   property of the pixel's integrand, whatever the sequence (each sample on its own is
//   uniformly distributed), so a long render tells what any other render's samples vary by.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "film/film.h"

namespace pmj {

struct PixelEstimates {
  int width = 0, height = 0;
  // Per pixel; a variance is +inf where it is unknown.
  std::vector<glm::dvec3> mean, variance, sample_variance;
  std::vector<uint32_t> samples;
};

// With class means a, b over n_a, n_b samples whose variance is s^2,
// E[(a - b)^2] = s^2 (1/n_a + 1/n_b), and the mean of all n_a + n_b samples has variance
// s^2 / (n_a + n_b); hence (a - b)^2 n_a n_b / (n_a + n_b)^2, unknown where a class is
// empty. The sample variance is unknown below two samples.
PixelEstimates pixel_estimates(const Film& film);

}  // namespace pmj
