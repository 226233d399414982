#include "sampling/pairing.h"

#include <array>
#include <bit>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "samplers/hash.h"

namespace pmj {

std::optional<Pairing> parse_pairing(std::string_view name) {
  for (Pairing p : all_pairings)
    if (pairing_name(p) == name) return p;
  return std::nullopt;
}

std::string_view pairing_name(Pairing pairing) {
  switch (pairing) {
    case Pairing::naive:
      return "naive";
    case Pairing::shuffled:
      return "shuffled";
    case Pairing::stratified:
      return "stratified";
  }
  return {};
}

std::vector<int> stratum_bits(int m, int axes) {
  std::vector<int> bits(size_t(axes), m / axes);
  for (int a = 0; a < m % axes; ++a) ++bits[size_t(a)];
  return bits;
}

IndexMap::IndexMap() {
  std::array<uint32_t, 32> identity;
  for (int k = 0; k < 32; ++k) identity[size_t(k)] = 1u << k;
  *this = IndexMap(identity);
}

IndexMap::IndexMap(const std::array<uint32_t, 32>& columns) {
  for (int byte = 0; byte < 4; ++byte)
    for (uint32_t v = 0; v < 256; ++v)
      for (int bit = 0; bit < 8; ++bit)
        if (v >> bit & 1) bytes_[size_t(256 * byte) + v] ^= columns[size_t(8 * byte + bit)];
}

namespace {

// A coordinate of a pattern's points as a linear function of the index: column k is the
// coordinate of index 1 << k, its leading bit the first binary digit.
using Axis = std::array<uint32_t, 32>;

// Over GF(2).
bool independent(std::span<const uint32_t> vectors) {
  std::array<uint32_t, 32> basis{};  // basis[b]: a vector whose highest bit is b
  for (uint32_t v : vectors) {
    while (v && basis[size_t(31 - std::countl_zero(v))]) v ^= basis[size_t(31 - std::countl_zero(v))];
    if (!v) return false;
    basis[size_t(31 - std::countl_zero(v))] = v;
  }
  return true;
}

// Whether the points of indices below 2^c lie in distinct cells of the grid with bits[a]
// leading bits of axis a. A point's cell is its coordinates' leading bits, a linear function
// of its index, so they do when the cells of the index bits below c are independent.
bool distinct_cells(std::span<const Axis* const> axes, std::span<const int> bits, int c) {
  std::array<uint32_t, 32> cells{};
  for (int k = 0; k < c; ++k)
    for (size_t a = 0; a < axes.size(); ++a)
      if (bits[a] > 0) cells[size_t(k)] = cells[size_t(k)] << bits[a] | (*axes[a])[size_t(k)] >> (32 - bits[a]);
  return independent(std::span(cells).first(size_t(c)));
}

// The same for the grid stratum_bits(m) gives over the axes (c <= m).
bool fills_grid(std::span<const Axis* const> axes, int m, int c) {
  return distinct_cells(axes, stratum_bits(m, int(axes.size())), c);
}

// Of the 2D grids of 2^m cells over two axes (a bits of the one, m - a of the other), how
// many the first 2^m points fill: the elementary intervals a (0, m, 2)-net would fill.
int filled_intervals(const std::array<const Axis*, 2>& plane, int m) {
  int filled = 0;
  for (int a = 0; a <= m; ++a) filled += distinct_cells(plane, std::array{a, m - a}, m);
  return filled;
}

// A 2D pattern's coordinates as functions of the index: the pixel's, or a partner's read
// through its map.
struct Coordinates {
  Axis x{}, y{};
};

// The map whose partner fills `grid` (axes that may point into `partner`) at every power of
// two. Column m is chosen among random candidates (bit m, random bits below) under which the
// prefix of 2^(m+1) fills its grid and the first m+1 columns stay independent on the next
// prefix's grid, without which no later column could fill that one. With no `planes` it is
// the first such. With planes, up to 2^16 points, it is the best of the first few by how many
// elementary intervals its prefix fills in those 2D projections: the 3D grid asks for one
// shape of cell over pixel x and time, and motion blur integrates along that projection.
IndexMap stratifying_map(const DigitalMatrices& matrices, std::span<const Axis* const> grid,
                         std::span<const std::array<const Axis*, 2>> planes, Coordinates& partner, uint64_t seed) {
  constexpr int candidates = 32, scored_levels = 16;
  SplitMix64 rng(seed);
  std::array<uint32_t, 32> columns{};
  for (int m = 0; m < 32; ++m) {
    auto choose = [&](uint32_t column) {
      const std::array<uint32_t, 2> p = matrices.point(column);
      partner.x[size_t(m)] = p[0], partner.y[size_t(m)] = p[1];
    };
    const int wanted = !planes.empty() && m < scored_levels ? candidates : 1;
    int best_score = -1, valid = 0;
    uint32_t best = 0;
    for (int attempt = 0; attempt < 4096 && valid < wanted; ++attempt) {
      const uint32_t column = 1u << m | (rng.next_u32() & ((1u << m) - 1));
      choose(column);
      if (!fills_grid(grid, m + 1, m + 1) || (m < 31 && !fills_grid(grid, m + 2, m + 1))) continue;
      ++valid;
      int score = 0;
      if (wanted > 1)
        for (const auto& plane : planes) score += filled_intervals(plane, m + 1);
      if (score > best_score) best_score = score, best = column;
    }
    if (valid == 0) throw std::logic_error("StratifiedOrders: no map stratifies 2^" + std::to_string(m + 1) + " points");
    columns[size_t(m)] = best;
    choose(best);
  }
  return IndexMap(columns);
}

}  // namespace

StratifiedOrders::StratifiedOrders(const DigitalMatrices& matrices) {
  Coordinates pixel;
  for (int k = 0; k < 32; ++k) {
    const std::array<uint32_t, 2> p = matrices.point(1u << k);
    pixel.x[size_t(k)] = p[0], pixel.y[size_t(k)] = p[1];
  }
  // Distinct seeds give distinct maps, so that lens, light and BSDF, paired with each other,
  // are not tied together. Scoring the 4D maps' projections too, as the time maps' are, gave
  // nothing on seven scenes and cost depth of field 15% at 256 spp.
  Coordinates lens, light, bsdf, time, time_with_lens;
  auto four_d = [&](Coordinates& partner, uint64_t seed) {
    return stratifying_map(matrices, std::array<const Axis*, 4>{&pixel.x, &partner.x, &pixel.y, &partner.y}, {},
                           partner, seed);
  };
  lens_ = four_d(lens, 1);
  light_ = four_d(light, 2);
  bsdf_ = four_d(bsdf, 3);
  time_ = stratifying_map(matrices, std::array<const Axis*, 3>{&pixel.x, &time.x, &pixel.y},
                          std::array<std::array<const Axis*, 2>, 2>{{{&pixel.x, &time.x}, {&pixel.y, &time.x}}}, time,
                          4);
  time_with_lens_ = stratifying_map(
      matrices, std::array<const Axis*, 5>{&pixel.x, &lens.x, &time_with_lens.x, &pixel.y, &lens.y},
      std::array<std::array<const Axis*, 2>, 4>{{{&pixel.x, &time_with_lens.x},
                                                 {&pixel.y, &time_with_lens.x},
                                                 {&lens.x, &time_with_lens.x},
                                                 {&lens.y, &time_with_lens.x}}},
      time_with_lens, 5);
}

const StratifiedOrders& StratifiedOrders::get(const DigitalMatrices& matrices) {
  // One set of orders per set of matrices; there are two (Sobol' and pmj02).
  static std::mutex mutex;
  static std::vector<std::pair<const DigitalMatrices*, std::unique_ptr<StratifiedOrders>>> made;
  std::lock_guard lock(mutex);
  for (const auto& [m, orders] : made)
    if (m == &matrices) return *orders;
  made.emplace_back(&matrices, std::make_unique<StratifiedOrders>(matrices));
  return *made.back().second;
}

}  // namespace pmj
