// Uniform random points: a counter-based hash of (seed, pattern, index), so any sample is
// available directly and patterns are independent.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "samplers/batched_draws.h"
#include "samplers/bits.h"
#include "samplers/hash.h"
#include "samplers/point.h"

namespace pmj {

class RandomSequence {
 public:
  static constexpr std::string_view name = "random";
  static constexpr std::string_view summary = "uniform random (counter-based hash)";
  // No strata to lose: a digit xor of uniform points leaves them uniform.
  static constexpr bool keeps_dyadic_intervals = true;

  struct Pattern {
    uint64_t key;
    Point2 sample(uint32_t index) const {
      uint64_t bits = mix64(key ^ (uint64_t(index) * 0xd1b54a32d192ed03ull));
      return {to_unit_float(high_word(bits)), to_unit_float(low_word(bits))};
    }
    // sample(indices[k]) into out[k], vectorised (batched_draws.h).
    void sample(std::span<const uint32_t> indices, std::span<Point2> out) const {
      batched::random_hash(key, indices, out);
    }
    // Any split of independent samples gives two independent estimates; the PMJ rule is
    // kept so that every sequence's classes split each power-of-two prefix evenly.
    int sample_class(uint32_t index) const { return index_class(index); }
  };

  explicit RandomSequence(uint64_t seed) : seed_key_(seed_key(seed)) {}
  Pattern pattern(uint64_t domain, uint32_t dimension) const {
    return {pattern_key(domain_key(seed_key_, domain), dimension)};
  }

 private:
  uint64_t seed_key_;
};

}  // namespace pmj
