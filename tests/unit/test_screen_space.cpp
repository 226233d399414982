// Screen-space modes: the first samples of a 4x4 block are stratified together, the mask's
// first samples are blue noise across the screen, and every pixel keeps its own stratified,
// unbiased sequence.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <set>

#include "sampling/pixel_sampler.h"
#include "support/stratification.h"

namespace pmj {
namespace {

using test::each_cell_holds;
using test::is_02_net;

// A dimension at a bounce.
struct Pair {
  Dimension dimension;
  uint32_t bounce = 0;
};

std::ostream& operator<<(std::ostream& out, Pair p) { return out << pair_index(p.dimension, p.bounce); }

template <class S>
Point2 sample_of(PixelSampler<S>& samples, int x, int y, uint32_t i, Pair pair) {
  samples.start_pixel(x, y);
  samples.start(i);
  return samples.get(pair.dimension, pair.bounce);
}

// The first samples of the 16 pixels of a block, in the pixel pair and in a light pair, are a
// (0,4,2)-net for pmj02 and stratified in the 4x4 grid for pmj, in blocks anywhere.
TEST(ScreenSpace, BlocksStratifyTheFirstSamplesOfEach4x4Block) {
  auto check = [](const auto& sequence, bool net) {
    PixelSampler samples(sequence, {PixelSampling::box, Pairing::shuffled, ScreenSpace::blocks});
    for (auto [bx, by] : {std::pair{0, 0}, {12, 4}, {400, 296}})
      for (Pair dimension : {Pair{Dimension::pixel}, Pair{Dimension::light, 0}, Pair{Dimension::bsdf, 2}}) {
        std::vector<Point2> first;
        for (int y = by; y < by + 4; ++y)
          for (int x = bx; x < bx + 4; ++x) first.push_back(sample_of(samples, x, y, 0, dimension));
        EXPECT_TRUE(net ? is_02_net(first) : each_cell_holds(first, 4, 4, 1))
            << "block at " << bx << "," << by << " dimension " << dimension;
      }
  };
  check(Pmj02Sequence(3), true);
  check(SobolOwenSequence(3), true);
  check(PmjSequence(3), false);
}

// A pixel's own sequence is digit-shifted, not replaced: its power-of-two prefixes stay
// (0,m,2)-nets in every mode.
TEST(ScreenSpace, EachPixelKeepsItsOwnNets) {
  Pmj02Sequence pmj02(3);
  for (ScreenSpace screen : {ScreenSpace::blocks, ScreenSpace::blue_noise}) {
    PixelSampler samples(pmj02, {PixelSampling::box, Pairing::shuffled, screen});
    for (auto [x, y] : {std::pair{0, 0}, {5, 9}, {130, 77}})
      for (Pair dimension : {Pair{Dimension::pixel}, Pair{Dimension::light, 1}}) {
        std::vector<Point2> points;
        for (uint32_t i = 0; i < 1024; ++i) points.push_back(sample_of(samples, x, y, i, dimension));
        for (uint32_t n = 1; n <= 1024; n *= 2)
          EXPECT_TRUE(is_02_net(std::span(points).first(n)))
              << screen_space_name(screen) << " pixel " << x << "," << y << " prefix " << n;
      }
  }
}

// Over seeds, a pixel's first and later samples are uniform: the estimate of the quarter
// disk's area (1/2) from one sample, over 4096 seeds, is within four standard errors, and so
// is the 2D histogram of the first samples on a 4x4 grid by a chi-square test.
TEST(ScreenSpace, SamplesStayUniformOverSeeds) {
  constexpr uint32_t seeds = 4096;
  for (ScreenSpace screen : {ScreenSpace::blocks, ScreenSpace::blue_noise})
    for (uint32_t index : {0u, 1u, 5u}) {
      double hits = 0;
      std::vector<double> counts(16, 0);
      for (uint32_t s = 0; s < seeds; ++s) {
        Pmj02Sequence pmj02(s);
        PixelSampler samples(pmj02, {PixelSampling::box, Pairing::shuffled, screen});
        Point2 p = sample_of(samples, 37, 21, index, Pair{Dimension::light, 0});
        hits += double(p.x) * p.x + double(p.y) * p.y < 2 / std::numbers::pi;
        counts[size_t(int(p.y * 4) * 4 + int(p.x * 4))] += 1;
      }
      double mean = hits / seeds, se = std::sqrt(0.25 / seeds);
      EXPECT_NEAR(mean, 0.5, 4 * se) << screen_space_name(screen) << " sample " << index;
      double chi2 = 0, expected = seeds / 16.0;
      for (double c : counts) chi2 += (c - expected) * (c - expected) / expected;
      EXPECT_LT(chi2, 37.7) << screen_space_name(screen) << " sample " << index;  // 99.9% of chi2(15)
    }
}

// The mean power, over the 64x64 tile, of the values' DFT at frequencies up to 1/8 cycle per
// pixel, over their mean power at all nonzero frequencies (white noise: 1).
double low_frequency_power(const std::vector<double>& values) {
  constexpr int n = 64;
  double mean = 0;
  for (double v : values) mean += v / values.size();
  std::vector<std::complex<double>> twiddle(n);
  for (int k = 0; k < n; ++k) twiddle[size_t(k)] = std::polar(1.0, -2 * std::numbers::pi * k / n);
  double low = 0, all = 0;
  int low_count = 0, all_count = 0;
  for (int fy = 0; fy < n; ++fy)
    for (int fx = 0; fx < n; ++fx) {
      if (fx == 0 && fy == 0) continue;
      std::complex<double> sum = 0;
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          sum += (values[size_t(y * n + x)] - mean) * twiddle[size_t((fx * x + fy * y) % n)];
      double power = std::norm(sum);
      all += power, ++all_count;
      double ux = (fx < n / 2 ? fx : fx - n) / double(n), uy = (fy < n / 2 ? fy : fy - n) / double(n);
      if (std::hypot(ux, uy) <= 0.125) low += power, ++low_count;
    }
  return (low / low_count) / (all / all_count);
}

TEST(ScreenSpace, TheMaskHoldsEveryRankOnceAsBlueNoise) {
  const BlueNoiseMask& mask = BlueNoiseMask::get();
  std::set<uint32_t> ranks;
  std::vector<double> values;
  for (uint32_t y = 0; y < BlueNoiseMask::size; ++y)
    for (uint32_t x = 0; x < BlueNoiseMask::size; ++x) ranks.insert(mask.rank(x, y)), values.push_back(mask.rank(x, y));
  EXPECT_EQ(ranks.size(), BlueNoiseMask::ranks);
  EXPECT_EQ(*ranks.rbegin(), BlueNoiseMask::ranks - 1);
  // Measured 0.0003; a random arrangement gives about 1.
  EXPECT_LT(low_frequency_power(values), 0.01);
}

// Across a 64x64 region of pixels, the first samples' coordinates are blue noise in the
// blue-noise mode (measured 0.0003: the mask's, rotated) and white otherwise (about 1; with
// 128 frequencies in the band its standard error is about 0.09).
TEST(ScreenSpace, BlueNoiseFirstSamplesAreBlueAcrossTheScreen) {
  for (ScreenSpace screen : {ScreenSpace::independent, ScreenSpace::blue_noise}) {
    Pmj02Sequence pmj02(11);
    PixelSampler samples(pmj02, {PixelSampling::box, Pairing::shuffled, screen});
    for (Pair dimension : {Pair{Dimension::pixel}, Pair{Dimension::light, 0}}) {
      std::vector<double> xs, ys;
      for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
          Point2 p = sample_of(samples, x + 100, y + 30, 0, dimension);
          // Rotation wraps values; the mask's order is kept on the circle, so measure the
          // cosine and sine of each coordinate's angle.
          xs.push_back(std::cos(2 * std::numbers::pi * p.x));
          ys.push_back(std::cos(2 * std::numbers::pi * p.y));
        }
      for (const auto* v : {&xs, &ys}) {
        double power = low_frequency_power(*v);
        if (screen == ScreenSpace::blue_noise)
          EXPECT_LT(power, 0.1) << "dimension " << dimension;
        else
          EXPECT_NEAR(power, 1.0, 0.4) << "dimension " << dimension;
      }
    }
  }
}

TEST(ScreenSpace, OnlySequencesThatKeepTheirStrataUnderAnXor) {
  for (const char* name : {"random", "sobol-xor", "sobol-owen", "pj", "pmj", "pmj02"})
    EXPECT_TRUE(supports_screen_space(make_sequence(name, 1), ScreenSpace::blue_noise)) << name;
  for (const char* name : {"halton-rot", "halton-owen", "sobol-rot", "pjbn", "pmjbn", "pmj02bn"})
    EXPECT_FALSE(supports_screen_space(make_sequence(name, 1), ScreenSpace::blocks)) << name;
  for (const auto& info : sequence_catalogue())
    EXPECT_TRUE(supports_screen_space(make_sequence(info.name, 1), ScreenSpace::independent)) << info.name;
}

}  // namespace
}  // namespace pmj
