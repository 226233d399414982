#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "allocation_bound.h"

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

TEST(SeedSpread, RefusesOneRenderAndOtherSizes) {
  SeedSpread spread(4);
  EXPECT_THROW(spread.add(Film(3, 1)), std::invalid_argument);
  spread.add(Film(2, 2));
  EXPECT_THROW(spread.variances(), std::logic_error);
}

}  // namespace
}  // namespace pmj
