// The film's exact sums: order- and split-independent, exact where the resolution allows,
// rounded to nearest-even below it, and stored losslessly as words.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "film/exact_sum.h"
#include "film/film.h"

namespace pmj {
namespace {

using Sum = ExactSum<PixelSums::sum_fraction_bits>;

// Floats over the whole range a sample may take: both signs, 2^-60 to near 2^31, subnormals,
// zeros.
std::vector<float> awkward_samples(uint32_t seed, size_t n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> exponent(-60.0f, 30.9f);
  std::vector<float> v(n);
  for (float& x : v) x = std::exp2(exponent(rng)) * (rng() & 1 ? -1.0f : 1.0f);
  v[0] = 0.0f, v[1] = -0.0f, v[2] = 1e-40f, v[3] = 0x1.fffffep30f, v[4] = -0x1.fffffep30f;
  return v;
}

TEST(ExactSum, IsTheSameInEveryOrderAndEverySplit) {
  const std::vector<float> samples = awkward_samples(1, 4096);
  Sum forward;
  for (float x : samples) forward.add(x);
  std::mt19937 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<float> shuffled = samples;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    // Split at random points into partial sums, added in reverse.
    std::vector<Sum> parts(1 + rng() % 16);
    for (float x : shuffled) parts[rng() % parts.size()].add(x);
    Sum total;
    for (auto it = parts.rbegin(); it != parts.rend(); ++it) total += *it;
    EXPECT_EQ(total, forward) << "trial " << trial;
  }
}

// Every float from 2^-39 up is a whole multiple of 2^-62 at 24 bits of mantissa: exact.
TEST(ExactSum, HoldsEverySampleAbove2ToTheMinus39Exactly) {
  for (float x : {1.0f, 0.1f, -3.5f, 0x1p-39f, 0x1.fffffep30f, 1.17549435e-38f * 0x1p110f}) {
    Sum s;
    s.add(x);
    EXPECT_EQ(s.value(), double(x)) << x;
  }
  // Sums far past float precision: 2^26 halves (a float sum would stall at 2^24 * 0.5).
  Sum s;
  for (int i = 0; i < (1 << 26); ++i) s.add(0.5f);
  EXPECT_EQ(s.value(), double(1 << 25));
}

TEST(ExactSum, RoundsBelowItsResolutionToNearestEven) {
  // At F = 2 the unit is 1/4: 0.125 is a tie between 0 and 0.25 and goes to 0 (even); 0.375
  // to 0.5 (even: 2 units); 0.3125 to 0.25.
  auto one = [](float x) {
    ExactSum<2> s;
    s.add(x);
    return s.value();
  };
  EXPECT_EQ(one(0.125f), 0.0);
  EXPECT_EQ(one(0.375f), 0.5);
  EXPECT_EQ(one(0.3125f), 0.25);
  EXPECT_EQ(one(-0.375f), -0.5);
  EXPECT_EQ(one(0x1p-100f), 0.0);  // shifted past every bit
  EXPECT_EQ(one(1e-45f), 0.0);     // the smallest subnormal
}

TEST(ExactSum, SquaresAreExactProducts) {
  ExactSum<PixelSums::square_fraction_bits> s;
  s.add_square(3.0f);
  s.add_square(-0.5f);
  s.add_square(0x1.fffffep30f);  // the largest accepted sample: its square is exact too
  const double big = double(0x1.fffffep30f);
  EXPECT_EQ(s.value(), 9.0 + 0.25 + big * big);
}

// add() and add_square() take a short path where the scaled value fits 64 bits: it gives
// the bits the general one does, at both resolutions, on either side of the switch and in
// the rounding ties of each (every sample converted through mantissa and exponent alone).
TEST(ExactSum, ShortPathEqualsTheGeneralOne) {
  std::vector<float> samples = awkward_samples(4, 20000);
  for (float x : {0x1p1f, 0x1.fffffep0f, 0x1p15f, 0x1.6a09e6p15f, 0x1.6a09e8p15f, 0x1p-63f, 0x1.8p-63f, 0x1.8p-17f})
    samples.insert(samples.end(), {x, -x});
  auto general = [](auto& sum, float x, bool square) {
    int exponent;
    const uint64_t mantissa = uint64_t(std::ldexp(std::abs(std::frexp(x, &exponent)), 24));
    if (square) sum.add_scaled(mantissa * mantissa, 2 * (exponent - 24), false);
    else sum.add_scaled(mantissa, exponent - 24, std::signbit(x));
  };
  for (float x : samples) {
    Sum fast, slow;
    fast.add(x), general(slow, x, false);
    EXPECT_EQ(fast, slow) << x;
    ExactSum<PixelSums::square_fraction_bits> fast_square, slow_square;
    fast_square.add_square(x), general(slow_square, x, true);
    EXPECT_EQ(fast_square, slow_square) << x;
    ExactSum<2> coarse, coarse_slow;  // every sample below 2^-3 rounds here
    coarse.add(x), general(coarse_slow, x, false);
    EXPECT_EQ(coarse, coarse_slow) << x;
  }
}

TEST(ExactSum, RoundTripsThroughWords) {
  for (float x : awkward_samples(3, 64)) {
    Sum s;
    s.add(x);
    s.add(x);
    EXPECT_EQ(Sum::from_words(s.words()), s);
  }
  Sum negative;
  negative.add(-1.0f);
  EXPECT_EQ(negative.words()[3], 0xffffffffu);  // two's complement
  EXPECT_EQ(Sum::from_words(negative.words()).value(), -1.0);
}

TEST(PixelSums, AcceptOnlyFiniteSamplesBelowTheLimit) {
  EXPECT_TRUE(PixelSums::accepts(glm::vec3(0x1.fffffep30f, -0x1.fffffep30f, 0)));
  EXPECT_FALSE(PixelSums::accepts(glm::vec3(0x1p31f, 0, 0)));
  EXPECT_FALSE(PixelSums::accepts(glm::vec3(0, -0x1p31f, 0)));
  EXPECT_FALSE(PixelSums::accepts(glm::vec3(0, 0, NAN)));
  EXPECT_FALSE(PixelSums::accepts(glm::vec3(INFINITY, 0, 0)));
}

// Merging two pixels' sums is accumulating all their samples in one.
TEST(PixelSums, MergeEqualsOneAccumulation) {
  const std::vector<float> samples = awkward_samples(4, 300);
  PixelSums one, first, second;
  for (size_t i = 0; i < samples.size(); ++i) {
    const glm::vec3 v(samples[i], samples[(i + 1) % samples.size()], 0.25f);
    one.add(int(i % 2), v);
    (i % 3 ? first : second).add(int(i % 2), v);
  }
  second.merge(first);
  EXPECT_EQ(second, one);
  EXPECT_EQ(second.samples(), 300u);
}

}  // namespace
}  // namespace pmj
