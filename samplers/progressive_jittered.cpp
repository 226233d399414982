#include "samplers/progressive_jittered.h"

#include <bit>
#include <cassert>

#include "samplers/toroidal_grid.h"

namespace pmj {

namespace {

// Builds a pj or pmj sequence level by level. With n = 4^k points, one in each cell of the
// 2^k x 2^k grid, each cell splits into four sub-quadrants (2^(k+1) per axis). Samples
// n..2n-1 go to the sub-quadrant diagonally opposite that of sample i - n; samples 2n..3n-1
// to one of the two remaining sub-quadrants, picked at random; samples 3n..4n-1 to the last.
// pj places each point uniformly in its sub-quadrant. pmj also keeps the 1D projections
// stratified: each coordinate is drawn in a free strip of width 1/(points after this pass)
// inside the sub-quadrant's range, which always exists because every half column (row) of
// the grid receives exactly as many points as it has free strips.
class Generator {
 public:
  Generator(Jitter kind, uint32_t count, uint64_t seed)
      : multi_jittered_(kind == Jitter::pmj || kind == Jitter::pmjbn),
        candidates_(jitter_kind(kind).candidates),
        rng_(seed),
        points_(count),
        free_x_(count),
        free_y_(count) {}

  std::vector<FixedPoint2> run() {
    const uint32_t count = uint32_t(points_.size());
    points_[0] = {rng_.next_u32(), rng_.next_u32()};
    if (candidates_ > 1) grid_.insert(points_[0]);
    for (uint32_t n = 1, k = 0; n < count; n *= 4, ++k) {
      // Sub-quadrant coordinates at k + 1 bits.
      auto quadrant = [&](uint32_t v) { return v >> (31 - k); };
      begin_pass(2 * n);
      for (uint32_t i = 0; i < n; ++i)
        place(n + i, quadrant(points_[i][0]) ^ 1, quadrant(points_[i][1]) ^ 1, k + 1);
      if (2 * n >= count) break;
      begin_pass(4 * n);
      for (uint32_t i = 0; i < n; ++i) {
        uint32_t qx = quadrant(points_[i][0]), qy = quadrant(points_[i][1]);
        (rng_.below(2) ? qx : qy) ^= 1;
        place(2 * n + i, qx, qy, k + 1);
        place(3 * n + i, qx ^ 1, qy ^ 1, k + 1);
      }
    }
    return std::move(points_);
  }

 private:
  // Marks the strips (at resolution 1/total) of the points placed so far.
  void begin_pass(uint32_t total) {
    strip_bits_ = std::countr_zero(total);
    if (candidates_ > 1) grid_.resize_for(total);
    if (!multi_jittered_) return;
    std::fill(free_x_.begin(), free_x_.begin() + total, true);
    std::fill(free_y_.begin(), free_y_.begin() + total, true);
    for (uint32_t i = 0; i < total / 2; ++i) {
      free_x_[strip(points_[i][0])] = false;
      free_y_[strip(points_[i][1])] = false;
    }
  }

  uint32_t strip(uint32_t v) const { return strip_bits_ ? v >> (32 - strip_bits_) : 0; }

  // b uniformly random bits, 0 <= b <= 32.
  uint32_t random_bits(uint32_t b) { return b == 0 ? 0 : rng_.next_u32() >> (32 - b); }

  // A coordinate inside cell `cell` of a grid with 2^bits cells per axis, in a free strip.
  uint32_t coordinate(uint32_t cell, uint32_t bits, const std::vector<bool>& free) {
    if (!multi_jittered_) return (cell << (32 - bits)) | random_bits(32 - bits);
    // The cell covers 2^(strip_bits - bits) strips: try random ones until a free one turns up.
    uint32_t sub_bits = strip_bits_ - bits;
    for (;;) {
      uint32_t s = (cell << sub_bits) | random_bits(sub_bits);
      if (free[s]) return (s << (32 - strip_bits_)) | random_bits(32 - strip_bits_);
    }
  }

  // The farthest of the candidates from the points placed so far (Mitchell's best
  // candidate); with one candidate, the plain construction.
  void place(uint32_t index, uint32_t qx, uint32_t qy, uint32_t bits) {
    FixedPoint2 best{};
    double best_distance = -1;
    for (uint32_t c = 0; c < candidates_; ++c) {
      FixedPoint2 p{coordinate(qx, bits, free_x_), coordinate(qy, bits, free_y_)};
      if (candidates_ == 1) {
        best = p;
        break;
      }
      double d = grid_.nearest_squared(p, best_distance);
      if (d > best_distance) best = p, best_distance = d;
    }
    points_[index] = best;
    if (multi_jittered_) {
      free_x_[strip(best[0])] = false;
      free_y_[strip(best[1])] = false;
    }
    if (candidates_ > 1) grid_.insert(best);
  }

  bool multi_jittered_;
  uint32_t candidates_;
  SplitMix64 rng_;
  std::vector<FixedPoint2> points_;
  std::vector<bool> free_x_, free_y_;
  uint32_t strip_bits_ = 0;
  ToroidalGrid grid_;
};

}  // namespace

std::vector<FixedPoint2> generate_progressive_jittered(Jitter kind, uint32_t count,
                                                       uint64_t seed) {
  assert(std::has_single_bit(count));
  if (kind == Jitter::pmj02bn) return generate_stochastic_02(count, jitter_kind(kind).candidates, seed);
  return Generator(kind, count, seed).run();
}

JitterTables::JitterTables(Jitter kind)
    : kind_(kind),
      log2_size_(jitter_kind(kind).log2_table_size),
      count_(jitter_kind(kind).table_count),
      built_(new std::once_flag[count_]),
      tables_(new std::vector<FixedPoint2>[count_]) {}

const FixedPoint2* JitterTables::table(uint32_t t) const {
  std::call_once(built_[t], [&] {
    tables_[t] = generate_progressive_jittered(kind_, size(), hash_combine(uint64_t(kind_), t));
  });
  return tables_[t].data();
}

const JitterTables& JitterTables::get(Jitter kind) {
  static const JitterTables pj(Jitter::pj), pmj(Jitter::pmj), pjbn(Jitter::pjbn),
      pmjbn(Jitter::pmjbn), pmj02bn(Jitter::pmj02bn);
  static const std::array<const JitterTables*, 5> all{&pj, &pmj, &pjbn, &pmjbn, &pmj02bn};
  return *all[size_t(kind)];
}

}  // namespace pmj
