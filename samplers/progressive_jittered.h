// Progressive jittered (pj), progressive multi-jittered (pmj) and their blue-noise variants
// (pjbn, pmjbn, pmj02bn), generated into tables that are built on first use, then served by
// random access. pj and pmj are generated as in Christensen, Kensler and Kilpatrick (EGSR
// 2018); the blue-noise variants make the same choices but keep, of several candidates, the
// one farthest from the earlier points (pmj02bn: stochastic_02.cpp).
//
// A pattern reads one of `count` independent tables, chosen by hash, and randomises the
// values:
//   - pj, pmj: a nested uniform (Owen) scramble of the values, which keeps every
//     elementary-interval count and so every stratification the table has;
//   - blue noise: a symmetry of the square (swapping x and y, reflecting each axis) and a
//     random rotation on the torus (Cranley-Patterson), as pbrt-v4 does with its pmj02bn
//     tables. Only a rotation keeps both the distances and each point's uniform distribution:
//     on the stratified sets, an Owen scramble took pmjbn's mean minimum distance at 1024
//     points from 0.20/sqrt(n) to 0.085 and a random digit xor to 0.10 (plain pmj: 0.089);
//     symmetries that keep dyadic intervals but no random shift left the estimates biased
//     (t = 6 on a step function over 1024 trials). The strata move with the points: every
//     elementary grid, shifted by the rotation, still holds one point per cell.
//
// Dimension pair 0 (the pixel) reads its table in order: every prefix is stratified as the
// table is. Other pairs read theirs through a shuffle of the index. Distinct
// tables alone are not enough: two tables built by the same schedule and read in the same
// order put sample i in the same place of their construction, and a pixel's dimension
// pairs combined coordinate by coordinate then integrated worse than random points (pmj:
// 1.43e-2 against 1.26e-2 mean error at 1024 samples). The shuffle maps every prefix onto
// an aligned block of the table: pj's and pmj's squares hold there, but pmj's 1D strata
// only in some blocks. The blue-noise tables guarantee their prefixes only (pmj02bn's are
// nets, its other blocks need not be), so they are shuffled within each level [2^k, 2^(k+1))
// instead: every power-of-two prefix reads the same points as in order. Samples past `size`
// continue in further independently chosen, shuffled and randomised tables: stratified within
// each block of `size`, not across.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "samplers/batched_draws.h"
#include "samplers/bits.h"
#include "samplers/hash.h"
#include "samplers/point.h"

namespace pmj {

// A point as 32-bit binary fractions.
using FixedPoint2 = std::array<uint32_t, 2>;

enum class Jitter { pj, pmj, pjbn, pmjbn, pmj02bn };

// What distinguishes the table-driven sequences: how a table is generated and how many there
// are. Blue-noise tables cost far more to generate, so there are fewer and smaller ones.
struct JitterKind {
  std::string_view name;
  std::string_view summary;
  uint32_t candidates;  // best-candidate choices per point; 1 for the plain constructions
  int log2_table_size;
  uint32_t table_count;
};

constexpr JitterKind jitter_kind(Jitter kind) {
  switch (kind) {
    case Jitter::pj:
      return {"pj", "progressive jittered (Christensen et al. 2018)", 1, 16, 32};
    case Jitter::pmj:
      return {"pmj", "progressive multi-jittered (Christensen et al. 2018)", 1, 16, 32};
    case Jitter::pjbn:
      return {"pjbn", "pj with best-candidate blue noise", 16, 12, 32};
    case Jitter::pmjbn:
      return {"pmjbn", "pmj with best-candidate blue noise", 32, 12, 32};
    case Jitter::pmj02bn:
      return {"pmj02bn", "progressive (0,2) with best-candidate blue noise", 32, 12, 32};
  }
  return {};
}

// The first `count` (a power of two) samples of one sequence of the kind.
std::vector<FixedPoint2> generate_progressive_jittered(Jitter kind, uint32_t count, uint64_t seed);

// pmj02bn's generator (stochastic_02.cpp).
std::vector<FixedPoint2> generate_stochastic_02(uint32_t count, uint32_t candidates,
                                                uint64_t seed);

// The tables of one kind. Each table is generated on first use (from a seed fixed by the
// kind and its number), so a process pays only for the tables it reads; threads may build
// different tables at once.
class JitterTables {
 public:
  explicit JitterTables(Jitter kind);
  static const JitterTables& get(Jitter kind);

  int log2_size() const { return log2_size_; }
  uint32_t size() const { return 1u << log2_size_; }
  uint32_t count() const { return count_; }
  const FixedPoint2* table(uint32_t t) const;

 private:
  Jitter kind_;
  int log2_size_;
  uint32_t count_;
  std::unique_ptr<std::once_flag[]> built_;
  std::unique_ptr<std::vector<FixedPoint2>[]> tables_;
};

// A permutation of the indices that maps each level [2^k, 2^(k+1)) onto itself: a nested
// uniform scramble of the digits below the leading one.
constexpr uint32_t shuffle_within_level(uint32_t j, uint32_t seed) {
  int k = int(std::bit_width(j)) - 1;
  if (k <= 0) return j;
  uint32_t below = j ^ (1u << k);
  return (1u << k) | nested_uniform_scramble(below << (32 - k), seed) >> (32 - k);
}

template <Jitter J>
class ProgressiveJitteredSequence {
 public:
  static constexpr Jitter kind = J;
  static constexpr bool blue_noise = jitter_kind(J).candidates > 1;
  // An Owen scramble maps dyadic intervals onto dyadic intervals; a rotation does not.
  static constexpr bool keeps_dyadic_intervals = !blue_noise;
  static constexpr std::string_view name = jitter_kind(J).name;
  static constexpr std::string_view summary = jitter_kind(J).summary;

  class Pattern {
   public:
    Pattern(const JitterTables& tables, uint64_t key, uint32_t dimension)
        : tables_(&tables), key_(key), dimension_(dimension), block0_(block(0)) {}

    Point2 sample(uint32_t i) const {
      auto [s, j] = locate(i);
      FixedPoint2 p = s.table[j];
      if constexpr (blue_noise) {
        if (s.symmetry & 1) std::swap(p[0], p[1]);
        if (s.symmetry & 2) p[0] = ~p[0];
        if (s.symmetry & 4) p[1] = ~p[1];
        return {to_unit_float(p[0] + s.x_seed), to_unit_float(p[1] + s.y_seed)};
      } else {
        return {to_unit_float(nested_uniform_scramble(p[0], s.x_seed)),
                to_unit_float(nested_uniform_scramble(p[1], s.y_seed))};
      }
    }
    // sample(indices[k]) into out[k]. pj and pmj read their first table, every pattern's
    // first 2^16 samples, vectorised (batched_draws.h), and redraw the indices past it one by
    // one: each further table is found by hashes of its block. Blue noise draws one by one
    // throughout: its shuffle scrambles as many digits as each index has, its symmetries
    // differ by block, and its tables hold 4096 samples.
    void sample(std::span<const uint32_t> indices, std::span<Point2> out) const {
      if constexpr (!blue_noise)
        batched::jittered_owen({block0_.table, uint32_t(tables_->log2_size()), block0_.shuffle_seed,
                                block0_.x_seed, block0_.y_seed},
                               indices, out);
      for (size_t k = 0; k < indices.size(); ++k)
        if (blue_noise || indices[k] >> tables_->log2_size()) out[k] = sample(indices[k]);
    }
    // The paper's rule on the table's own index (see bits.h), so that a shuffled pattern's
    // classes are the table's.
    int sample_class(uint32_t i) const { return index_class(locate(i).second); }

   private:
    struct Block {
      const FixedPoint2* table;
      uint32_t x_seed, y_seed;  // of the Owen scrambles, or the rotation offsets
      uint32_t shuffle_seed, symmetry;
    };

    // Dimension pairs d < count of one domain use distinct tables.
    Block block(uint32_t b) const {
      uint64_t h = hash_combine(pattern_key(key_, dimension_), b);
      uint64_t h2 = mix64(h);
      uint32_t table = (high_word(key_) + dimension_ + b) % tables_->count();
      bool in_order = dimension_ == 0 && b == 0;
      return {tables_->table(table), high_word(h), low_word(h),
              in_order ? 0u : (high_word(h2) | 1u), low_word(h2) & 7u};
    }

    // The block serving sample i, and the index within its table.
    std::pair<Block, uint32_t> locate(uint32_t i) const {
      const int low = 32 - tables_->log2_size();
      uint32_t b = i >> tables_->log2_size();
      Block s = b == 0 ? block0_ : block(b);
      uint32_t j = i & (tables_->size() - 1);
      if (s.shuffle_seed) {
        if constexpr (blue_noise) {
          j = shuffle_within_level(j, s.shuffle_seed);
        } else {
          j = nested_uniform_scramble(j << low, s.shuffle_seed) >> low;
        }
      }
      return {s, j};
    }

    const JitterTables* tables_;
    uint64_t key_;
    uint32_t dimension_;
    Block block0_;
  };

  explicit ProgressiveJitteredSequence(uint64_t seed)
      : tables_(&JitterTables::get(J)), seed_key_(seed_key(seed)) {}
  Pattern pattern(uint64_t domain, uint32_t dimension) const {
    return Pattern(*tables_, domain_key(seed_key_, domain), dimension);
  }

 private:
  const JitterTables* tables_;
  uint64_t seed_key_;
};

using PjSequence = ProgressiveJitteredSequence<Jitter::pj>;
using PmjSequence = ProgressiveJitteredSequence<Jitter::pmj>;
using PjbnSequence = ProgressiveJitteredSequence<Jitter::pjbn>;
using PmjbnSequence = ProgressiveJitteredSequence<Jitter::pmjbn>;
using Pmj02bnSequence = ProgressiveJitteredSequence<Jitter::pmj02bn>;

}  // namespace pmj
