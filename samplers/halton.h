// The Halton sequence, randomised by Cranley-Patterson rotation or by nested scrambling of
// the digits. Dimension pair 0 uses bases 2 and 3; pair d uses the primes p(2d) and
// p(2d+1), as multi-dimensional Halton does: the same bases in two pairs would make them
// correlated (Halton cannot be reordered by an index scramble without losing its mixed-
// radix stratification). Pairs d and d + halton_dimension_pairs share bases.
//
// Patterns of different domains start at random index offsets: any n consecutive indices
// hit every residue class mod b^k where b^k divides n, so every prefix keeps the
// stratification of the unshifted sequence.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "samplers/bits.h"
#include "samplers/hash.h"
#include "samplers/point.h"

namespace pmj {

constexpr uint32_t halton_dimension_pairs = 256;

// The radical inverse of n in the prime base number `base_index` (0 -> 2, 1 -> 3, ...) as
// a 32-bit binary fraction: plain, or with each digit passed through an affine permutation
// of the digits chosen by the digits before it (a nested scramble; for bases 2 and 3 the
// affine maps are all the permutations, so it is Owen's nested uniform scramble).
uint32_t radical_inverse(uint32_t base_index, uint64_t n);
uint32_t scrambled_radical_inverse(uint32_t base_index, uint64_t n, uint32_t seed);

enum class HaltonRandomisation { rotation, scrambled };

template <HaltonRandomisation R>
class HaltonSequence {
 public:
  static constexpr std::string_view name = R == HaltonRandomisation::rotation ? "halton-rot"
                                                                               : "halton-owen";
  static constexpr std::string_view summary =
      R == HaltonRandomisation::rotation ? "Halton (2,3) with Cranley-Patterson rotation"
                                         : "Halton (2,3) with Owen scrambling in each base";
  // The y coordinate is base 3: a digit xor in base 2 does not keep its strata.
  static constexpr bool keeps_dyadic_intervals = false;

  struct Pattern {
    uint32_t base_x, base_y, offset, x_seed, y_seed;

    Point2 sample(uint32_t i) const {
      uint64_t n = uint64_t(i) + offset;
      if constexpr (R == HaltonRandomisation::rotation)
        // Adding modulo 2^32 is rotating modulo 1.
        return {to_unit_float(radical_inverse(base_x, n) + x_seed),
                to_unit_float(radical_inverse(base_y, n) + y_seed)};
      else
        return {to_unit_float(scrambled_radical_inverse(base_x, n, x_seed)),
                to_unit_float(scrambled_radical_inverse(base_y, n, y_seed))};
    }
    // sample(indices[k]) into out[k], one by one: the digit loops divide 64-bit integers by
    // the base, and x86's vector instructions have no integer division.
    void sample(std::span<const uint32_t> indices, std::span<Point2> out) const {
      for (size_t k = 0; k < indices.size(); ++k) out[k] = sample(indices[k]);
    }
    // Classes by the pattern's own index: exact halves of every aligned block of 4; the
    // base-2 coordinate's strips at 2^k for odd k are all the structure they keep.
    int sample_class(uint32_t i) const { return index_class(i); }
  };

  explicit HaltonSequence(uint64_t seed) : seed_key_(seed_key(seed)) {}
  Pattern pattern(uint64_t domain, uint32_t dimension) const {
    uint64_t a = pattern_key(domain_key(seed_key_, domain), dimension), b = mix64(a);
    uint32_t pair = dimension % halton_dimension_pairs;
    return {2 * pair, 2 * pair + 1, high_word(a), low_word(a), high_word(b)};
  }

 private:
  uint64_t seed_key_;
};

using HaltonRotSequence = HaltonSequence<HaltonRandomisation::rotation>;
using HaltonOwenSequence = HaltonSequence<HaltonRandomisation::scrambled>;

}  // namespace pmj
