#include "pairing.h"

#include <algorithm>
#include <array>
#include <bit>
#include <memory>
#include <mutex>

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

namespace {

// The grid stratum_bits(m, Axes) gives: the cell of a point, from its coordinates in the
// order of the axes. A cell is the concatenation of the coordinates' leading bits, so a
// coordinate left at zero adds none.
template <size_t Axes>
class Grid {
 public:
  explicit Grid(int m) {
    const std::vector<int> b = stratum_bits(m, int(Axes));
    std::copy(b.begin(), b.end(), bits_.begin());
  }
  uint32_t cell(const std::array<uint32_t, Axes>& coordinates) const {
    uint64_t c = 0;
    // In 64 bits an axis with no bits shifts its coordinate out entirely.
    for (size_t a = 0; a < Axes; ++a) c = c << bits_[a] | uint64_t(coordinates[a]) >> (32 - bits_[a]);
    return uint32_t(c);
  }

 private:
  std::array<int, Axes> bits_{};
};

// The cells of a level's points: pixel index i paired with order index j lies in cell
// fixed[i] | partner[j], the pixel's own fields (with any partner that stays put) and the
// reordered partner's, each tabulated once per level. The search below asks for cells tens
// of millions of times.
struct LevelCells {
  std::vector<uint32_t> fixed, partner;
  uint32_t operator()(uint32_t i, uint32_t j) const { return fixed[i] | partner[j]; }
};

// `fixed(i)` and `partner(j)`: the grid's coordinates with the other side's left at zero.
template <size_t Axes, class Fixed, class Partner>
LevelCells level_cells(const Grid<Axes>& grid, uint32_t end, Fixed fixed, Partner partner) {
  LevelCells cells{std::vector<uint32_t>(end), std::vector<uint32_t>(end)};
  for (uint32_t i = 0; i < end; ++i) cells.fixed[i] = grid.cell(fixed(i)), cells.partner[i] = grid.cell(partner(i));
  return cells;
}

// Reorders level [s, 2s) of `order` (indices into the sequence) by swaps that do not raise
// the number of points sharing a cell of the grid `cell_of(i, j)` gives for pixel index i
// paired with order index j; stops when no cell is shared. One side of each swap is a point
// in a shared cell, found by rejection: near the end, when few cells are shared, two random
// points would almost never touch one (the search then took 1.5 s for its five orders).
void stratify_level(std::vector<uint32_t>& order, uint32_t s, int m, const LevelCells& cell_of, SplitMix64& rng) {
  std::vector<uint16_t> count(size_t(1) << m, 0);
  int64_t collisions = 0;
  auto add = [&](uint32_t i, uint32_t j) { collisions += count[cell_of(i, j)]++ > 0; };
  auto remove = [&](uint32_t i, uint32_t j) { collisions -= --count[cell_of(i, j)] > 0; };
  for (uint32_t i = 0; i < 2 * s; ++i) add(i, order[i]);
  const uint64_t budget = 2048ull * s;
  for (uint64_t step = 0; step < budget && collisions > 0; ++step) {
    // A shared cell holds a point of this level: the points below it fill a coarser grid
    // that this one refines.
    uint32_t a;
    do a = s + rng.below(s);
    while (count[cell_of(a, order[a])] < 2);
    const uint32_t b = s + rng.below(s);
    if (a == b) continue;
    const int64_t before = collisions;
    remove(a, order[a]), remove(b, order[b]);
    add(a, order[b]), add(b, order[a]);
    if (collisions <= before) {
      std::swap(order[a], order[b]);
    } else {
      remove(a, order[b]), remove(b, order[a]);
      add(a, order[a]), add(b, order[b]);
    }
  }
}

}  // namespace

StratifiedOrders::StratifiedOrders(const DigitalMatrices& matrices) {
  constexpr uint32_t size = 1u << log2_size;
  std::vector<std::array<uint32_t, 2>> p(size);
  for (uint32_t i = 0; i < size; ++i) p[i] = matrices.point(i);
  const std::array<std::vector<uint32_t>*, 5> orders = {&lens_, &light_, &bsdf_, &time_, &time_with_lens_};
  for (auto* order : orders) {
    order->resize(size);
    for (uint32_t i = 0; i < size; ++i) (*order)[i] = i;
  }
  SplitMix64 rng(0x5eed);
  for (uint32_t s = 1; s < size; s *= 2) {
    const int m = std::countr_zero(s) + 1;
    // A random start within the level, so that the search is not biased to the identity, and
    // so that the three 4D orders differ: paired with each other they are as if shuffled.
    for (auto* order : orders)
      for (uint32_t k = s; k < 2 * s; ++k) std::swap((*order)[k], (*order)[s + rng.below(k - s + 1)]);
    const Grid<3> grid3(m);
    const Grid<4> grid4(m);
    const Grid<5> grid5(m);
    const LevelCells cells4 = level_cells(
        grid4, 2 * s, [&](uint32_t i) { return std::array{p[i][0], 0u, p[i][1], 0u}; },
        [&](uint32_t j) { return std::array{0u, p[j][0], 0u, p[j][1]}; });
    for (auto* order : {&lens_, &light_, &bsdf_}) stratify_level(*order, s, m, cells4, rng);
    // Asking one time order to stratify both 3D and 5D left both short (3850 and 3978 of the
    // 4096 cells at the last level, against 4068 and about as many for one each).
    stratify_level(time_, s, m,
                   level_cells(
                       grid3, 2 * s, [&](uint32_t i) { return std::array{p[i][0], 0u, p[i][1]}; },
                       [&](uint32_t j) { return std::array{0u, p[j][0], 0u}; }),
                   rng);
    // The lens order of this level is final by now.
    stratify_level(time_with_lens_, s, m,
                   level_cells(
                       grid5, 2 * s,
                       [&](uint32_t i) {
                         const uint32_t l = lens_[i];
                         return std::array{p[i][0], p[l][0], 0u, p[i][1], p[l][1]};
                       },
                       [&](uint32_t j) { return std::array{0u, 0u, p[j][0], 0u, 0u}; }),
                   rng);
  }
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
