// How much any adaptive sampler could gain on an image: the error of the best allocation of
// a render's samples to its pixels, for an oracle that knows every pixel's error.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "film/film.h"

namespace pmj {

// The RMSE of the best allocation of the same total of samples, over the RMSE of giving every
// pixel the same count. `variances[i]`: pixel i's error variance at that count; each pixel's
// variance is taken to fall as n^(-2 alpha), as the image's own does (alpha = 1/2 for
// independent samples). Minimising sum v_i (n_i / n)^(-2 alpha) under a fixed sum of n_i gives
// n_i in proportion to v_i^(1 / (2 alpha + 1)); counts are continuous and uncapped, so no
// sampler that only chooses counts does better under that model.
double best_allocation_ratio(std::span<const double> variances, double alpha);

// Each pixel's variance over independent renders (seeds) of the same image: the unbiased
// sample variance of its value, summed over R, G and B.
class SeedSpread {
 public:
  explicit SeedSpread(size_t pixels) : sum_(pixels), sum_squares_(pixels) {}
  void add(const Film& film);
  // As if `other`'s renders had been added to these.
  void merge(const SeedSpread& other);
  int renders() const { return renders_; }
  std::vector<double> variances() const;  // needs two renders

 private:
  std::vector<glm::dvec3> sum_, sum_squares_;
  int renders_ = 0;
};

// best_allocation_ratio from the variances over two sets of renders, with the bias of their
// noise taken out. Noisy variances look like differences between pixels worth exploiting, so
// the ratio of variances over k renders comes out low, by about c / (k - 1) (the variance of
// a variance estimate falls as 1/(k - 1)); the ratio over each set alone and over both
// together give c. Both sets need two renders.
double debiased_allocation_ratio(const SeedSpread& first, const SeedSpread& second, double alpha);

// The same bound with no model of how a pixel's variance falls: the RMSE ratio of the best
// choice of every pixel's count among `counts` (strictly ascending), spending what counts[at]
// for every pixel spends, over the RMSE of that uniform render. variances[k][i]: pixel i's
// variance at counts[k], measured. Two neighbouring choices may be mixed in proportion (the
// lower convex hull of each pixel's counts and variances), which makes the total exact. That
// relaxation only helps the oracle, and so does choosing on noisy variances and being judged
// on the same ones (the expected least of noisy sums is at most the least expected sum): the
// ratio is a lower bound, in expectation, on that of any sampler that stops pixels at these
// counts.
double measured_allocation_ratio(std::span<const std::vector<double>> variances, std::span<const uint32_t> counts,
                                 size_t at);

// A ratio from variances over k renders is low by about c / (k - 1). From the ratio over two
// sets of renders together (k = k_first + k_second) and the mean of the ratios over each set
// alone, the ratio with c taken out.
double debiased_ratio(double together, double apart, int k_first, int k_second);

}  // namespace pmj
