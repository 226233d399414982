// Pairing the pixel with the lens, time, first light point and first BSDF direction: the
// stratified orders reach full stratification in 4D, 3D and 5D at every power-of-two prefix,
// through the renderer's own sample access, and the three pairings differ in the error of a 4D
// integral as the seed says.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <set>
#include <string>

#include "pairing.h"
#include "pixel_radiance.h"

namespace pmj {
namespace {

// The cell of a point in the grid of stratum_bits(m, axes), coordinates listed in its axis
// order.
uint32_t cell(const std::vector<float>& coordinates, int m) {
  auto bits = stratum_bits(m, int(coordinates.size()));
  uint32_t c = 0;
  for (size_t a = 0; a < coordinates.size(); ++a)
    c = c << bits[a] | uint32_t(double(coordinates[a]) * double(1u << bits[a]));
  return c;
}

struct Draw {
  Point2 pixel, lens, light, bsdf;
  float time;
};

template <class S>
std::vector<Draw> draws(const S& sequence, Pairing pairing, bool lens_drawn, uint64_t domain, uint32_t n) {
  PixelSamples<S> samples(sequence, {PixelSampling::box, pairing}, lens_drawn);
  samples.start_pixel(int(domain), 0);
  std::vector<Draw> out;
  for (uint32_t i = 0; i < n; ++i) {
    samples.start(i);
    out.push_back({samples.get(dimensions::pixel), samples.get(dimensions::lens), samples.get(dimensions::light(0)),
                   samples.get(dimensions::bsdf(0)), samples.get(dimensions::time).x});
  }
  return out;
}

// Cells of the 4D (pixel + lens, pixel + first light point, pixel + first BSDF direction),
// 3D (pixel + time) or 5D (pixel + lens + time) grid holding a point, among the first 2^m
// draws.
enum class Combination { pixel_lens, pixel_light, pixel_bsdf, pixel_time, all };
size_t occupied(const std::vector<Draw>& d, int m, Combination which) {
  std::set<uint32_t> cells;
  for (uint32_t i = 0; i < (1u << m); ++i) {
    const Draw& s = d[i];
    switch (which) {
      case Combination::pixel_lens:
        cells.insert(cell({s.pixel.x, s.lens.x, s.pixel.y, s.lens.y}, m));
        break;
      case Combination::pixel_light:
        cells.insert(cell({s.pixel.x, s.light.x, s.pixel.y, s.light.y}, m));
        break;
      case Combination::pixel_bsdf:
        cells.insert(cell({s.pixel.x, s.bsdf.x, s.pixel.y, s.bsdf.y}, m));
        break;
      case Combination::pixel_time:
        cells.insert(cell({s.pixel.x, s.time, s.pixel.y}, m));
        break;
      case Combination::all:
        cells.insert(cell({s.pixel.x, s.lens.x, s.time, s.pixel.y, s.lens.y}, m));
        break;
    }
  }
  return cells.size();
}

// With the pixel's samples read in order and the lens, time, first light point and first
// BSDF direction through the stratified orders, every power-of-two prefix up to the table's
// 4096 holds one point in every cell, for several
// pixels and the three digital sequences that keep strata. Owen scrambling and digit xor map
// dyadic cells onto dyadic cells, so the orders, computed on the bare points, survive. Past
// the table, each block of 4096 is stratified on its own.
TEST(StratifiedPairing, EveryPrefixFillsThe4D3DAnd5DGrids) {
  static constexpr Combination four_d[] = {Combination::pixel_lens, Combination::pixel_light, Combination::pixel_bsdf};
  constexpr int table = StratifiedOrders::log2_size;
  auto check = [](const auto& sequence, const std::string& name) {
    for (uint64_t domain : {0u, 77u, 123456u}) {
      auto with_lens = draws(sequence, Pairing::stratified, true, domain, 3u << table);
      auto without = draws(sequence, Pairing::stratified, false, domain, 3u << table);
      for (int m = 1; m <= table; ++m) {
        for (Combination c : four_d)
          EXPECT_EQ(occupied(with_lens, m, c), 1u << m) << name << " 4D " << int(c) << ", 2^" << m;
        EXPECT_EQ(occupied(with_lens, m, Combination::all), 1u << m) << name << " 5D, 2^" << m;
        EXPECT_EQ(occupied(without, m, Combination::pixel_time), 1u << m) << name << " 3D, 2^" << m;
      }
      for (uint32_t block : {1u, 2u}) {
        auto first = [&](const std::vector<Draw>& d) {
          return std::vector<Draw>(d.begin() + (block << table), d.begin() + ((block + 1) << table));
        };
        for (Combination c : four_d)
          EXPECT_EQ(occupied(first(with_lens), table, c), 1u << table) << name << " 4D " << int(c) << ", block " << block;
        EXPECT_EQ(occupied(first(with_lens), table, Combination::all), 1u << table) << name << " block " << block;
        EXPECT_EQ(occupied(first(without), table, Combination::pixel_time), 1u << table) << name << " block " << block;
      }
    }
  };
  check(Pmj02Sequence(5), "pmj02");
  check(SobolOwenSequence(5), "sobol-owen");
  check(SobolXorSequence(5), "sobol-xor");
}

// Naive pairing reads scrambles of the same points in the same order: the 4D points of 256
// samples fill only 16 of the 256 cells (the two patterns' strata move together). Shuffled
// orders fill about as many as independent points would, 1 - 1/e of them.
TEST(StratifiedPairing, NaivePairingCorrelatesAndShufflingDecorrelates) {
  Pmj02Sequence pmj02(5);
  constexpr int m = 8;
  size_t naive = 0, shuffled = 0;
  constexpr int pixels = 32;
  for (uint64_t domain = 0; domain < pixels; ++domain) {
    naive += occupied(draws(pmj02, Pairing::naive, true, domain, 1u << m), m, Combination::pixel_lens);
    shuffled += occupied(draws(pmj02, Pairing::shuffled, true, domain, 1u << m), m, Combination::pixel_lens);
  }
  EXPECT_LE(double(naive) / pixels, 32.0);
  // Independent points: 256 (1 - (255/256)^256) = 162 cells on average, s.d. about 5.
  EXPECT_NEAR(double(shuffled) / pixels, 162.0, 8.0);
}

// The orders only reorder points within each level [2^k, 2^(k+1)): a pattern's power-of-two
// prefixes hold the same points in every pairing.
TEST(StratifiedPairing, OrdersPermuteWithinLevels) {
  const auto& orders = StratifiedOrders::get(pmj02_matrices);
  for (bool lens : {false, true}) {
    constexpr uint32_t n = 1u << (StratifiedOrders::log2_size + 1);
    for (uint32_t s = 1; s < n; s *= 2) {
      std::set<uint32_t> level_lens, level_time;
      for (uint32_t i = s; i < 2 * s; ++i) level_lens.insert(orders.lens(i)), level_time.insert(orders.time(i, lens));
      EXPECT_EQ(level_lens.size(), s);
      EXPECT_EQ(*level_lens.begin(), s);
      EXPECT_EQ(*level_lens.rbegin(), 2 * s - 1);
      EXPECT_EQ(level_time.size(), s);
      EXPECT_EQ(*level_time.begin(), s);
      EXPECT_EQ(*level_time.rbegin(), 2 * s - 1);
    }
    EXPECT_EQ(orders.lens(0), 0u);
  }
}

// The seed's ranking on a 4D integral, the pixel and lens of a thin-lens camera in miniature:
// f = 1 when x0 + x1 + y0 + y1 < 2 (a discontinuity across all four axes). Mean squared
// error over 4096 pixels at 256 samples, with tolerances of four standard errors: naive is
// worse than shuffled, stratified better.
TEST(StratifiedPairing, StratifiedBeatsShuffledBeatsNaiveOnA4DIntegral) {
  Pmj02Sequence pmj02(9);
  constexpr uint32_t n = 256, pixels = 4096;
  struct Error {
    double mse, se;
  };
  auto error = [&](Pairing pairing) {
    double sum = 0, sum_squares = 0;
    for (uint64_t domain = 0; domain < pixels; ++domain) {
      double hits = 0;
      for (const Draw& d : draws(pmj02, pairing, true, domain, n))
        hits += double(d.pixel.x) + double(d.lens.x) + double(d.pixel.y) + double(d.lens.y) < 2;
      double e = hits / n - 0.5;
      sum += e * e, sum_squares += e * e * e * e;
    }
    double mse = sum / pixels;
    return Error{mse, std::sqrt((sum_squares / pixels - mse * mse) / (pixels - 1))};
  };
  Error naive = error(Pairing::naive), shuffled = error(Pairing::shuffled), stratified = error(Pairing::stratified);
  RecordProperty("rmse_naive", std::to_string(std::sqrt(naive.mse)));
  RecordProperty("rmse_shuffled", std::to_string(std::sqrt(shuffled.mse)));
  RecordProperty("rmse_stratified", std::to_string(std::sqrt(stratified.mse)));
  EXPECT_GT(naive.mse - shuffled.mse, 4 * std::hypot(naive.se, shuffled.se));
  EXPECT_GT(shuffled.mse - stratified.mse, 4 * std::hypot(shuffled.se, stratified.se));
}

TEST(StratifiedPairing, OnlySequencesThatKeepStrataCanBeStratified) {
  EXPECT_TRUE(supports_pairing(make_sequence("pmj02", 1), Pairing::stratified));
  EXPECT_TRUE(supports_pairing(make_sequence("sobol-xor", 1), Pairing::stratified));
  EXPECT_FALSE(supports_pairing(make_sequence("sobol-rot", 1), Pairing::stratified));
  EXPECT_TRUE(supports_pairing(make_sequence("sobol-rot", 1), Pairing::naive));
  EXPECT_FALSE(supports_pairing(make_sequence("pmj", 1), Pairing::naive));
  EXPECT_FALSE(supports_pairing(make_sequence("random", 1), Pairing::stratified));
  for (const auto& info : sequence_catalogue())
    EXPECT_TRUE(supports_pairing(make_sequence(info.name, 1), Pairing::shuffled)) << info.name;
}

}  // namespace
}  // namespace pmj
