#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "analysis/allocation_bound.h"

namespace pmj {
namespace {

TEST(AllocationBound, EqualPixelsGainNothing) {
  std::vector<double> v(100, 0.3);
  EXPECT_NEAR(best_allocation_ratio(v, 0.5), 1.0, 1e-12);
  EXPECT_NEAR(best_allocation_ratio(v, 0.75), 1.0, 1e-12);
}

// For independent samples the best counts follow the standard deviations, and the ratio is
// E[sigma] / sqrt(E[sigma^2]): with halves of variance 1 and 16, 2.5 / sqrt(8.5).
TEST(AllocationBound, IndependentSamplesFollowTheStandardDeviation) {
  std::vector<double> v(50, 1.0);
  v.resize(100, 16.0);
  EXPECT_NEAR(best_allocation_ratio(v, 0.5), 2.5 / std::sqrt(8.5), 1e-12);
}

// The closed form against a search over every split of the samples between two groups.
TEST(AllocationBound, NoSplitDoesBetter) {
  for (double alpha : {0.5, 0.75, 1.0, 1.5}) {
    const double a = 1.0, b = 40.0;  // the groups' variances at the uniform count
    double best = INFINITY;
    for (int i = 1; i < 100000; ++i) {
      const double share = i / 100000.0;  // of the samples that go to group a, at half the pixels each
      best = std::min(best, a * std::pow(2 * share, -2 * alpha) + b * std::pow(2 * (1 - share), -2 * alpha));
    }
    EXPECT_NEAR(best_allocation_ratio(std::vector<double>{a, b}, alpha), std::sqrt(best / (a + b)), 1e-6)
        << "alpha " << alpha;
  }
}

TEST(AllocationBound, ConvergedPixelsTakeNoSamples) {
  // Half of the pixels exact: the other half gets every sample, twice the count.
  std::vector<double> v{0.0, 0.0, 2.0, 2.0};
  EXPECT_NEAR(best_allocation_ratio(v, 0.5), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(best_allocation_ratio(std::vector<double>{0.0, 0.0}, 0.5), 1.0);
}

// Variances measured over a few renders are noisy, and the noise looks like differences
// between pixels: the ratio from them comes out low. Half of 20,000 pixels have 16 times the
// variance of the others (bound 2.5 / sqrt(8.5) = 0.857); over 16 renders the plain ratio
// is low by about 0.014 (0.0165 of it, from 1/15 of the chi-square's relative variance), the
// debiased one is within 0.001 in simulations, and their spread over pixels is under 0.001.
TEST(AllocationBound, DebiasingTakesOutTheSeedsNoise) {
  constexpr int pixels = 20000;
  std::vector<double> truth(pixels);
  for (int i = 0; i < pixels; ++i) truth[size_t(i)] = i % 2 ? 1.0 : 16.0;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::array<SeedSpread, 2> halves{SeedSpread(pixels), SeedSpread(pixels)};
  for (int render = 0; render < 16; ++render) {
    Film film(pixels, 1);
    // The variance counts R, G and B; the value's lies in R alone.
    for (int i = 0; i < pixels; ++i) film.at(i, 0).add(0, glm::dvec3(std::sqrt(truth[size_t(i)]) * normal(rng), 0, 0));
    halves[size_t(render % 2)].add(film);
  }
  SeedSpread all = halves[0];
  all.merge(halves[1]);
  const double bound = best_allocation_ratio(truth, 0.5);
  EXPECT_LT(best_allocation_ratio(all.variances(), 0.5), bound - 0.01);
  EXPECT_NEAR(debiased_allocation_ratio(halves[0], halves[1], 0.5), bound, 0.004);
}

// Variances per count, indexed [count][pixel], from one function of the pixel and the count.
template <class F>
std::vector<std::vector<double>> measured(const std::vector<uint32_t>& counts, int pixels, F variance) {
  std::vector<std::vector<double>> v(counts.size(), std::vector<double>(size_t(pixels)));
  for (size_t k = 0; k < counts.size(); ++k)
    for (int i = 0; i < pixels; ++i) v[k][size_t(i)] = variance(i, double(counts[k]));
  return v;
}

// Two pixels at counts 1, 2, 4, spending 2 each: the noisy one takes one sample from the
// other and mixes its counts 2 and 4 half and half (variance 3), the other stays at 1 (1).
TEST(MeasuredAllocation, WorkedExample) {
  const std::vector<uint32_t> counts{1, 2, 4};
  const std::vector<std::vector<double>> v{{8, 1}, {4, 0.5}, {2, 0.25}};
  EXPECT_NEAR(measured_allocation_ratio(v, counts, 1), std::sqrt(4.0 / 4.5), 1e-12);
  EXPECT_NEAR(measured_allocation_ratio(v, counts, 0), 1.0, 1e-12);  // nothing to move
}

// A count whose variance lies above the chord of its neighbours is never chosen, and an exact
// pixel gives up everything above the smallest count: the noisy pixel mixes 1 and 5 half and
// half (variance 2.5), where taking the steps 1 -> 2 -> 5 as they come would reach 2.07.
TEST(MeasuredAllocation, SkipsCountsAboveTheHullAndExactPixels) {
  const std::vector<uint32_t> counts{1, 2, 5};
  const std::vector<std::vector<double>> v{{4, 0}, {3.9, 0}, {1, 0}};
  EXPECT_NEAR(measured_allocation_ratio(v, counts, 1), std::sqrt(2.5 / 3.9), 1e-12);
}

TEST(MeasuredAllocation, EqualPixelsGainNothing) {
  const std::vector<uint32_t> counts{16, 32, 48, 64, 128};
  const auto v = measured(counts, 10, [](int, double n) { return 3.0 / std::pow(n, 1.4); });
  for (size_t at = 0; at < counts.size(); ++at) EXPECT_NEAR(measured_allocation_ratio(v, counts, at), 1.0, 1e-12);
}

// Where every pixel's variance follows the model, the measured bound finds the model's
// optimum, from above: halves of noise 1 and 4 with independent samples (2.5 / sqrt(8.5)),
// chosen among the multiples of 4, which mixing turns into a polyline of 1/n.
TEST(MeasuredAllocation, FindsTheModelsOptimumWhereTheModelHolds) {
  std::vector<uint32_t> counts;
  for (uint32_t n = 16; n <= 1024; n += 4) counts.push_back(n);
  const auto v = measured(counts, 100, [](int i, double n) { return (i % 2 ? 1.0 : 16.0) * 64 / n; });
  const size_t at = size_t(std::find(counts.begin(), counts.end(), 64u) - counts.begin());
  const double model = best_allocation_ratio(std::vector<double>{1.0, 16.0}, 0.5);
  const double ratio = measured_allocation_ratio(v, counts, at);
  EXPECT_GE(ratio, model - 1e-12);
  EXPECT_LT(ratio, model + 1e-3);
}

// Pixels that stop improving at some count are what a single rate cannot describe: half of
// them reach their floor at 32 samples, and the measured bound gives them no more.
TEST(MeasuredAllocation, SeesWhereAPixelStopsImproving) {
  const std::vector<uint32_t> counts{16, 32, 64, 128};
  const auto v = measured(counts, 2, [](int i, double n) { return i ? 16 / n : 16 / std::min(n, 32.0); });
  // At 64 each: the first pixel stays at 32 (0.5) and gives 32 to the second, which mixes 64
  // and 128 half and half.
  EXPECT_NEAR(measured_allocation_ratio(v, counts, 2), std::sqrt((0.5 + (0.125 + 0.25) / 2) / 0.75), 1e-12);
  const std::vector<double> at64{0.5, 0.25};
  EXPECT_LT(measured_allocation_ratio(v, counts, 2), best_allocation_ratio(at64, 0.5));
}

TEST(MeasuredAllocation, RefusesMismatchedCounts) {
  const std::vector<std::vector<double>> v{{1}, {0.5}};
  EXPECT_THROW(measured_allocation_ratio(v, std::vector<uint32_t>{1}, 0), std::invalid_argument);
  EXPECT_THROW(measured_allocation_ratio(v, std::vector<uint32_t>{2, 2}, 0), std::invalid_argument);
  EXPECT_THROW(measured_allocation_ratio(v, std::vector<uint32_t>{1, 2}, 2), std::invalid_argument);
}

TEST(SeedSpread, UnbiasedVarianceOverRenders) {
  SeedSpread spread(2);
  for (double value : {1.0, 2.0, 6.0}) {
    Film film(2, 1);
    film.at(0, 0).add(0, glm::dvec3(value, 0.0, 2 * value));
    film.at(1, 0).add(1, glm::dvec3(4.0));
    spread.add(film);
  }
  std::vector<double> v = spread.variances();
  // The values 1, 2, 6 have mean 3 and unbiased variance 7; doubled, 28.
  EXPECT_NEAR(v[0], 7.0 + 28.0, 1e-12);
  EXPECT_NEAR(v[1], 0.0, 1e-12);
  EXPECT_EQ(spread.renders(), 3);
}

TEST(SeedSpread, MergedIsAsIfAddedTogether) {
  SeedSpread together(1), first(1), second(1);
  for (double value : {1.0, 2.0, 6.0, -3.0}) {
    Film film(1, 1);
    film.at(0, 0).add(1, glm::dvec3(value, 1.0, 0.5 * value));
    together.add(film);
    (value > 1.5 ? first : second).add(film);
  }
  first.merge(second);
  EXPECT_EQ(first.renders(), 4);
  EXPECT_NEAR(first.variances()[0], together.variances()[0], 1e-12);
  EXPECT_THROW(first.merge(SeedSpread(2)), std::invalid_argument);
}

TEST(SeedSpread, RefusesOneRenderAndOtherSizes) {
  SeedSpread spread(4);
  EXPECT_THROW(spread.add(Film(3, 1)), std::invalid_argument);
  spread.add(Film(2, 2));
  EXPECT_THROW(spread.variances(), std::logic_error);
}

}  // namespace
}  // namespace pmj
