// The comparator behind `pmjtrace check`: it passes images drawn from the reference's own
// distribution and fails biased or shifted ones.
#include <gtest/gtest.h>

#include <random>

#include "analysis/image_comparison.h"

namespace pmj {
namespace {

constexpr int width = 64, height = 48;

// The true value of a pixel: a ramp with a hard edge, as renders have them.
glm::dvec3 truth(int x, int y) {
  double v = 0.2 + 0.6 * x / width + (y > height / 2 ? 0.5 : 0.0);
  return {v, 0.5 * v, 0.25 * v};
}

// A film of `spp` samples per pixel, each the truth times a unit-mean exponential: skewed,
// like path-traced radiance. `transform` moves or scales what the film sees.
template <class Transform>
Film exponential_film(uint64_t seed, uint32_t spp, Transform transform) {
  std::mt19937_64 rng(seed);
  std::exponential_distribution<double> unit(1.0);
  Film film(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (uint32_t i = 0; i < spp; ++i) film.at(x, y).add(int(i & 1), transform(x, y) * unit(rng));
  return film;
}

Film exponential_film(uint64_t seed, uint32_t spp) { return exponential_film(seed, spp, truth); }

const PixelEstimates& reference() {
  static const PixelEstimates r = pixel_estimates(exponential_film(999, 4096));
  return r;
}

ImageComparison compare(const Film& film) {
  return compare_images(pixel_estimates(film), reference(), {});
}

// 20 images from the reference's distribution: every one passes both tests. With the Sidak
// correction at 1%, a pixel fails by chance once in ~160 images of 3072 pixels, far below
// the 0.25% of pixels allowed.
TEST(CompareImages, PassesImagesOfTheSameDistribution) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    ImageComparison c = compare(exponential_film(seed, 256));
    EXPECT_TRUE(c.passed({})) << "seed " << seed << ": pixels " << c.pixel_pass << ", rmse " << c.rmse
                              << " bound " << c.rmse_bound;
    EXPECT_NEAR(c.rmse / c.expected_rmse, 1.0, 0.1) << "seed " << seed;
  }
}

// A 10% brighter light, or the edge one pixel row away: both fail, for every seed.
TEST(CompareImages, FailsBiasedAndShiftedImages) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    ImageComparison brighter = compare(exponential_film(seed, 256, [](int x, int y) { return 1.1 * truth(x, y); }));
    EXPECT_FALSE(brighter.passed({})) << "seed " << seed << ": rmse " << brighter.rmse << " bound "
                                      << brighter.rmse_bound;
    ImageComparison shifted = compare(exponential_film(seed, 256, [](int x, int y) { return truth(x, y + 1); }));
    EXPECT_LT(shifted.pixel_pass, ComparisonSettings{}.min_pixel_pass) << "seed " << seed;
  }
}

// One pixel of value 1 from n samples, with the given variances.
PixelEstimates one_pixel(double variance, double sample_variance, uint32_t n = 16) {
  PixelEstimates e;
  e.width = e.height = 1;
  e.mean = {glm::dvec3(1.0)};
  e.variance = {glm::dvec3(variance)};
  e.sample_variance = {glm::dvec3(sample_variance)};
  e.samples = {n};
  return e;
}

// A pixel the reference knows exactly (zero variances) fails on any difference.
TEST(CompareImages, ExactPixelsMustAgreeExactly) {
  PixelEstimates reference = one_pixel(0, 0), image = one_pixel(0.1, 0.1);
  EXPECT_EQ(compare_images(image, reference, {}).pixel_pass, 1.0);
  image.mean[0].y = 1.0001;
  EXPECT_EQ(compare_images(image, reference, {}).pixel_pass, 0.0);
}

TEST(CompareImages, RefusesMismatchedOrUnknownImages) {
  PixelEstimates a = one_pixel(0.1, 0.1), wide = pixel_estimates(exponential_film(1, 4));
  EXPECT_THROW(compare_images(a, wide, {}), std::invalid_argument);
  PixelEstimates empty = pixel_estimates(Film(1, 1));
  EXPECT_THROW(compare_images(empty, a, {}), std::invalid_argument);
  EXPECT_THROW(compare_images(a, empty, {}), std::invalid_argument);
}

// Both estimates are unbiased for independent samples of unit variance: over many pixels
// the class estimate's mean matches 1/n within its standard error (an exponential's
// (a - b)^2 / 4 has a variance of about 2.6 / n^2 here; 3072 pixels put 4 standard errors
// at 12%), and the sample variance's matches 1 (its variance is 8 / n: 4 standard errors
// are 3%).
TEST(PixelEstimates, UnbiasedForIndependentSamples) {
  Film film = exponential_film(7, 64, [](int, int) { return glm::dvec3(1.0); });
  PixelEstimates estimates = pixel_estimates(film);
  double mean = 0;
  for (const auto& v : estimates.variance) mean += v.x;
  mean /= double(estimates.variance.size());
  EXPECT_NEAR(mean / (1.0 / 64), 1.0, 0.12);
  double sample_variance = 0;
  for (const auto& v : estimates.sample_variance) sample_variance += v.x;
  EXPECT_NEAR(sample_variance / double(estimates.sample_variance.size()), 1.0, 0.03);
}

}  // namespace
}  // namespace pmj
