// Pairing the pixel with the lens, time, first light point and first BSDF direction: the
// stratified orders reach full stratification in 4D, 3D and 5D at every power-of-two prefix,
// through the renderer's own sample access, and the three pairings differ in the error of a 4D
// integral as the seed says.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "samplers/hash.h"
#include "sampling/pairing.h"
#include "sampling/pixel_sampler.h"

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
  PixelSampler<S> samples(sequence, {PixelSampling::box, pairing}, lens_drawn);
  samples.start_pixel(int(domain), 0);
  std::vector<Draw> out;
  for (uint32_t i = 0; i < n; ++i) {
    samples.start(i);
    out.push_back({samples.get(Dimension::pixel), samples.get(Dimension::lens), samples.get(Dimension::light, 0),
                   samples.get(Dimension::bsdf, 0), samples.get(Dimension::time).x});
  }
  return out;
}

// Cells of the 4D (pixel + lens, pixel + first light point, pixel + first BSDF direction),
// 3D (pixel + time) or 5D (pixel + lens + time) grid of 2^m cells holding a point, among the
// draws [first, first + 2^m).
enum class Combination { pixel_lens, pixel_light, pixel_bsdf, pixel_time, all };
size_t occupied(const std::vector<Draw>& d, int m, Combination which, size_t first = 0) {
  std::vector<bool> held(size_t(1) << m);
  size_t cells = 0;
  for (size_t i = first; i < first + (size_t(1) << m); ++i) {
    const Draw& s = d[i];
    uint32_t c = 0;
    switch (which) {
      case Combination::pixel_lens:
        c = cell({s.pixel.x, s.lens.x, s.pixel.y, s.lens.y}, m);
        break;
      case Combination::pixel_light:
        c = cell({s.pixel.x, s.light.x, s.pixel.y, s.light.y}, m);
        break;
      case Combination::pixel_bsdf:
        c = cell({s.pixel.x, s.bsdf.x, s.pixel.y, s.bsdf.y}, m);
        break;
      case Combination::pixel_time:
        c = cell({s.pixel.x, s.time, s.pixel.y}, m);
        break;
      case Combination::all:
        c = cell({s.pixel.x, s.lens.x, s.time, s.pixel.y, s.lens.y}, m);
        break;
    }
    cells += !held[c];
    held[c] = true;
  }
  return cells;
}

constexpr Combination four_d[] = {Combination::pixel_lens, Combination::pixel_light, Combination::pixel_bsdf};

// With the pixel's samples read in order and the lens, time, first light point and first
// BSDF direction through the stratified maps, every power-of-two prefix up to 2^16 holds one
// point in every cell, for several pixels and the three digital sequences that keep strata.
// Owen scrambling and digit xor map dyadic cells onto dyadic cells, so the maps, found on the
// bare points, survive.
TEST(StratifiedPairing, EveryPrefixFillsThe4D3DAnd5DGrids) {
  constexpr int largest = 16;
  auto check = [](const auto& sequence, const std::string& name) {
    for (uint64_t domain : {0u, 123456u}) {
      auto with_lens = draws(sequence, Pairing::stratified, true, domain, 1u << largest);
      auto without = draws(sequence, Pairing::stratified, false, domain, 1u << largest);
      for (int m = 1; m <= largest; ++m) {
        for (Combination c : four_d)
          EXPECT_EQ(occupied(with_lens, m, c), 1u << m) << name << " 4D " << int(c) << ", 2^" << m;
        EXPECT_EQ(occupied(with_lens, m, Combination::all), 1u << m) << name << " 5D, 2^" << m;
        EXPECT_EQ(occupied(without, m, Combination::pixel_time), 1u << m) << name << " 3D, 2^" << m;
      }
    }
  };
  check(Pmj02Sequence(5), "pmj02");
  check(SobolOwenSequence(5), "sobol-owen");
  check(SobolXorSequence(5), "sobol-xor");
}

// A render that stops inside a level holds whole aligned blocks, and each is stratified as a
// prefix of its size is: every block of 2^j samples below 2^13, for every j.
TEST(StratifiedPairing, EveryAlignedBlockFillsItsGrids) {
  constexpr int largest = 13;
  const Pmj02Sequence pmj02(3);
  auto with_lens = draws(pmj02, Pairing::stratified, true, 77, 1u << largest);
  auto without = draws(pmj02, Pairing::stratified, false, 77, 1u << largest);
  for (int j = 1; j < largest; ++j)
    for (size_t first = size_t(1) << j; first < (size_t(1) << largest); first += size_t(1) << j) {
      for (Combination c : four_d)
        ASSERT_EQ(occupied(with_lens, j, c, first), 1u << j) << "4D " << int(c) << ", [" << first << ", +2^" << j << ")";
      ASSERT_EQ(occupied(with_lens, j, Combination::all, first), 1u << j) << "5D, [" << first << ", +2^" << j << ")";
      ASSERT_EQ(occupied(without, j, Combination::pixel_time, first), 1u << j) << "3D, [" << first << ", +2^" << j << ")";
    }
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

// Of the 2D elementary intervals of 2^m cells (a bits of one axis, m - a of the other) in the
// projections that pair a pixel coordinate with time, the share the first 2^m draws fill, over
// m = 1..12: the 3D and 5D grids ask for one shape each, and the time maps are chosen to fill
// the others too. The first map the grids allow fills 0.52-0.63 of them, the chosen ones
// 0.73-0.82.
TEST(StratifiedPairing, TimeFillsMostElementaryIntervalsWithThePixel) {
  constexpr int largest = 12;
  const Pmj02Sequence pmj02(21);
  auto share = [&](bool lens_drawn, auto pixel) {
    const auto d = draws(pmj02, Pairing::stratified, lens_drawn, 5, 1u << largest);
    int filled = 0, shapes = 0;
    for (int m = 1; m <= largest; ++m)
      for (int a = 0; a <= m; ++a, ++shapes) {
        std::set<uint32_t> cells;
        for (uint32_t i = 0; i < (1u << m); ++i)
          cells.insert(uint32_t(double(pixel(d[i])) * (1u << a)) << (m - a) |
                       uint32_t(double(d[i].time) * (1u << (m - a))));
        filled += cells.size() == (1u << m);
      }
    return double(filled) / shapes;
  };
  auto x = [](const Draw& s) { return s.pixel.x; };
  auto y = [](const Draw& s) { return s.pixel.y; };
  const double shares[] = {share(false, x), share(false, y), share(true, x), share(true, y)};
  std::printf("filled: time %.3f %.3f, time with lens %.3f %.3f\n", shares[0], shares[1], shares[2], shares[3]);
  for (double s : shares) EXPECT_GT(s, 0.7);
}

// The maps send every aligned block of 2^k indices onto an aligned block of 2^k: a pattern's
// power-of-two prefixes hold the same points in every pairing, and so does each level
// [2^k, 2^(k+1)).
TEST(StratifiedPairing, MapsKeepAlignedBlocks) {
  const auto& orders = StratifiedOrders::get(pmj02_matrices);
  SplitMix64 rng(11);
  for (int trial = 0; trial < 10000; ++trial) {
    const uint32_t i = rng.next_u32();
    for (int k = 0; k < 32; ++k) {
      const uint32_t block = uint32_t(i & ~((uint64_t(1) << k) - 1));  // the block's first index
      for (bool lens : {false, true}) ASSERT_EQ(orders.time_map(lens)(i) >> k, orders.time_map(lens)(block) >> k) << i;
      ASSERT_EQ(orders.lens_map()(i) >> k, orders.lens_map()(block) >> k) << i << " at 2^" << k;
      ASSERT_EQ(orders.light_map()(i) >> k, orders.light_map()(block) >> k) << i << " at 2^" << k;
      ASSERT_EQ(orders.bsdf_map()(i) >> k, orders.bsdf_map()(block) >> k) << i << " at 2^" << k;
    }
  }
  std::set<uint32_t> level;
  for (uint32_t i = 1u << 12; i < 1u << 13; ++i) level.insert(orders.light_map()(i));
  EXPECT_EQ(level.size(), 1u << 12);
  EXPECT_EQ(*level.begin(), 1u << 12);
  EXPECT_EQ(*level.rbegin(), (1u << 13) - 1);
  EXPECT_EQ(orders.lens_map()(0), 0u);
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
