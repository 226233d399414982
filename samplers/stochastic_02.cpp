// Stochastic generation of pmj02bn: a progressive (0,2) sequence built one point at a time,
// each the farthest from the earlier points (on the torus) of several candidates drawn among
// the cells every constraint still allows.
//
// While the prefix grows towards 2^m points,
//   - every elementary interval of area 2^-m (the grids 2^a x 2^(m-a)) holds at most one point,
//     so every power-of-two prefix is a (0,m,2)-net;
//   - within each class of the PMJ rule, every interval of area 2^(1-m) of the grids where
//     pmj02's classes are stratified (2^a x 2^b, a + b = m - 1, a - b not divisible by 3) holds
//     at most one point, so the classes keep the stratification of the digital pmj02.
// All of them are unions of cells of the 2^m x 2^m grid. A candidate cell is found by choosing
// a free column X and then the row Y digit by digit from the top: the row's first d digits
// settle one grid of each kind, so a depth-first search in random order checks each digit
// against two tables and finds a random allowed row, or shows that the column has none.
//
// Unlike the digital pmj02, aligned blocks other than the prefixes are not nets: asking that
// too (a (0,2)-sequence in the strict sense) left greedy placement stuck within the first 64
// points of every seed tried. Placement can also get stuck with prefixes only, rarely; the
// generator then starts again from another seed.
#include <algorithm>
#include <bit>
#include <optional>
#include <stdexcept>

#include "samplers/progressive_jittered.h"
#include "samplers/toroidal_grid.h"

namespace pmj {

namespace {

constexpr bool class_grid_is_stratified(int a, int b) { return (a - b) % 3 != 0; }

// The occupied intervals of a prefix of 2^k points: for each number d of row digits, the grid
// 2^(k-d) x 2^d, and per class the grid 2^(k-1-d) x 2^d where it is constrained.
struct PrefixIntervals {
  int k = 0;
  std::vector<bool> full;                   // (k + 1) grids of 2^k intervals
  std::array<std::vector<bool>, 2> classes;  // k grids of 2^(k-1) intervals, per class

  void reset(int level) {
    k = level;
    full.assign(size_t(k + 1) << k, false);
    for (auto& c : classes) c.assign(k == 0 ? 0 : size_t(k) << (k - 1), false);
  }
  bool class_constrained(int d) const { return d < k && class_grid_is_stratified(k - 1 - d, d); }
  // Cells (x, y) of the 2^k x 2^k grid; y_top is the first d digits of y.
  size_t full_index(uint32_t x, uint32_t y_top, int d) const {
    return (size_t(d) << k) | size_t(x >> d) << d | y_top;
  }
  size_t class_index(uint32_t x, uint32_t y_top, int d) const {
    return (size_t(d) << (k - 1)) | size_t(x >> (d + 1)) << d | y_top;
  }
  bool allows(uint32_t x, uint32_t y_top, int d, int c) const {
    if (full[full_index(x, y_top, d)]) return false;
    return !class_constrained(d) || !classes[c][class_index(x, y_top, d)];
  }
  void mark(uint32_t x, uint32_t y, int c) {
    for (int d = 0; d <= k; ++d) {
      uint32_t y_top = y >> (k - d);
      full[full_index(x, y_top, d)] = true;
      if (class_constrained(d)) classes[c][class_index(x, y_top, d)] = true;
    }
  }
};

class Stochastic02Generator {
 public:
  Stochastic02Generator(uint32_t count, uint32_t candidates, uint64_t seed)
      : count_(count), candidates_(candidates), rng_(seed) {}

  // The sequence, or nothing when a point found no allowed cell.
  std::optional<std::vector<FixedPoint2>> run() {
    points_.assign(1, {rng_.next_u32(), rng_.next_u32()});
    grid_.insert(points_[0]);
    for (uint32_t n = 1; n < count_; ++n) {
      if (std::has_single_bit(n)) begin_prefix(std::countr_zero(n) + 1);
      auto p = best_candidate(index_class(n));
      if (!p) return std::nullopt;
      add(*p);
    }
    return std::move(points_);
  }

 private:
  // The tables for the prefix growing to 2^m points, filled from the points so far.
  void begin_prefix(int m) {
    m_ = m;
    prefix_.reset(m);
    free_columns_.resize(size_t(1) << m);
    column_slot_.resize(size_t(1) << m);
    for (uint32_t x = 0; x < (1u << m); ++x) free_columns_[x] = column_slot_[x] = x;
    grid_.resize_for(1u << m);
    for (uint32_t i = 0; i < points_.size(); ++i) mark(points_[i], index_class(i));
  }

  void mark(const FixedPoint2& p, int c) {
    uint32_t x = p[0] >> (32 - m_);
    prefix_.mark(x, p[1] >> (32 - m_), c);
    take_column(x);
  }

  void add(const FixedPoint2& p) {
    mark(p, index_class(uint32_t(points_.size())));
    points_.push_back(p);
    grid_.insert(p);
  }

  void take_column(uint32_t x) {
    swap_columns(column_slot_[x], uint32_t(free_columns_.size() - 1));
    free_columns_.pop_back();
  }

  void swap_columns(uint32_t i, uint32_t j) {
    std::swap(free_columns_[i], free_columns_[j]);
    column_slot_[free_columns_[i]] = i;
    column_slot_[free_columns_[j]] = j;
  }

  // A random allowed row below the first d digits y_top, searched depth first.
  std::optional<uint32_t> row(uint32_t x, uint32_t y_top, int d, int c) {
    if (!prefix_.allows(x, y_top, d, c)) return std::nullopt;
    if (d == m_) return y_top;
    uint32_t first = rng_.next_u32() >> 31;
    for (uint32_t bit : {first, first ^ 1})
      if (auto y = row(x, y_top << 1 | bit, d + 1, c)) return y;
    return std::nullopt;
  }

  // A random allowed cell for a point of class c: columns in random order until one has a row.
  std::optional<FixedPoint2> random_cell(int c) {
    const auto free = uint32_t(free_columns_.size());
    for (uint32_t tried = 0; tried < free; ++tried) {
      swap_columns(tried, tried + rng_.below(free - tried));
      uint32_t x = free_columns_[tried];
      if (auto y = row(x, 0, 0, c))
        return FixedPoint2{x << (32 - m_) | rng_.next_u32() >> m_,
                           *y << (32 - m_) | rng_.next_u32() >> m_};
    }
    return std::nullopt;
  }

  std::optional<FixedPoint2> best_candidate(int c) {
    std::optional<FixedPoint2> best;
    double best_distance = -1;
    for (uint32_t k = 0; k < candidates_; ++k) {
      auto p = random_cell(c);
      if (!p) return std::nullopt;
      double d = grid_.nearest_squared(*p, best_distance);
      if (d > best_distance) best = p, best_distance = d;
    }
    return best;
  }

  uint32_t count_, candidates_;
  SplitMix64 rng_;
  std::vector<FixedPoint2> points_;
  int m_ = 0;
  PrefixIntervals prefix_;
  std::vector<uint32_t> free_columns_;  // the prefix's columns of no point yet, in any order
  std::vector<uint32_t> column_slot_;   // each column's place in free_columns_
  ToroidalGrid grid_;
};

}  // namespace

std::vector<FixedPoint2> generate_stochastic_02(uint32_t count, uint32_t candidates,
                                                uint64_t seed) {
  for (uint64_t attempt = 0; attempt < 1000; ++attempt)
    if (auto points = Stochastic02Generator(count, candidates, hash_combine(seed, attempt)).run())
      return *points;
  throw std::runtime_error("pmj02bn generation found no allowed cell in 1000 attempts");
}

}  // namespace pmj
