#include "pairing.h"

#include <array>
#include <bit>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>

#include "hash.h"

namespace pmj {

std::optional<Pairing> parse_pairing(std::string_view name) {
  for (Pairing p : {Pairing::naive, Pairing::shuffled, Pairing::stratified})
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

// Whether the points of indices below 2^c lie in distinct cells of the grid stratum_bits(m)
// gives over `axes` (c <= m). A point's cell is its coordinates' leading bits, a linear
// function of its index, so they do when the cells of the index bits below c are independent.
bool distinct_cells(std::span<const Axis* const> axes, int m, int c) {
  const std::vector<int> bits = stratum_bits(m, int(axes.size()));
  std::array<uint32_t, 32> cells{};
  for (int k = 0; k < c; ++k)
    for (size_t a = 0; a < axes.size(); ++a)
      if (bits[a] > 0) cells[size_t(k)] = cells[size_t(k)] << bits[a] | (*axes[a])[size_t(k)] >> (32 - bits[a]);
  return independent(std::span(cells).first(size_t(c)));
}

// The coordinates of a pattern read through a map.
struct Partner {
  Axis x{}, y{};
};

// The map whose partner fills `grid` (axes that may point into `partner`) at every power of
// two. Column m is the first of random candidates (bit m, random bits below) under which the
// prefix of 2^(m+1) fills its grid and the first m+1 columns stay independent on the next
// prefix's grid, without which no later column could fill that one.
IndexMap stratifying_map(const DigitalMatrices& matrices, std::span<const Axis* const> grid, Partner& partner,
                         uint64_t seed) {
  SplitMix64 rng(seed);
  std::array<uint32_t, 32> columns{};
  for (int m = 0; m < 32; ++m) {
    bool found = false;
    for (int attempt = 0; attempt < 1024 && !found; ++attempt) {
      columns[size_t(m)] = 1u << m | (rng.next_u32() & ((1u << m) - 1));
      const std::array<uint32_t, 2> p = matrices.point(columns[size_t(m)]);
      partner.x[size_t(m)] = p[0], partner.y[size_t(m)] = p[1];
      found = distinct_cells(grid, m + 1, m + 1) && (m == 31 || distinct_cells(grid, m + 2, m + 1));
    }
    if (!found) throw std::logic_error("StratifiedOrders: no map stratifies 2^" + std::to_string(m + 1) + " points");
  }
  return IndexMap(columns);
}

}  // namespace

StratifiedOrders::StratifiedOrders(const DigitalMatrices& matrices) {
  Partner pixel;
  for (int k = 0; k < 32; ++k) {
    const std::array<uint32_t, 2> p = matrices.point(1u << k);
    pixel.x[size_t(k)] = p[0], pixel.y[size_t(k)] = p[1];
  }
  // Distinct seeds give distinct maps, so that lens, light and BSDF, paired with each other,
  // are not tied together.
  Partner lens, light, bsdf, time, time_with_lens;
  lens_ = stratifying_map(matrices, std::array<const Axis*, 4>{&pixel.x, &lens.x, &pixel.y, &lens.y}, lens, 1);
  light_ = stratifying_map(matrices, std::array<const Axis*, 4>{&pixel.x, &light.x, &pixel.y, &light.y}, light, 2);
  bsdf_ = stratifying_map(matrices, std::array<const Axis*, 4>{&pixel.x, &bsdf.x, &pixel.y, &bsdf.y}, bsdf, 3);
  time_ = stratifying_map(matrices, std::array<const Axis*, 3>{&pixel.x, &time.x, &pixel.y}, time, 4);
  time_with_lens_ = stratifying_map(
      matrices, std::array<const Axis*, 5>{&pixel.x, &lens.x, &time_with_lens.x, &pixel.y, &lens.y}, time_with_lens, 5);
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
