// Digital (0,2)-sequences in base 2, evaluated directly from their generator matrices:
// Sobol' (dimensions 0 and 1) and pmj02. Each pattern shuffles its sample order by a nested
// uniform scramble of the index and randomises the point values (rotation, digit xor or
// nested uniform "Owen" scrambling).
//
// Why pmj02 lives here: Helmer, Christensen and Kensler (EGSR 2021) generate pmj02 by
// placing sample 2^k + i in the sibling stratum, at resolution 2^-(k+1), of sample
// i ^ xor_k, with fresh random bits below. That is a randomised digital sequence whose
// generator matrices C satisfy xor_k = (column k of C^-1) without its diagonal bit; for
// pmj02 they are the mod-2 unsigned Stirling numbers of the first kind. Evaluating C * i
// and Owen-scrambling the result gives the same distribution with random access and no
// table: the scramble's independent random flips play the role of the fresh bits.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "samplers/batched_draws.h"
#include "samplers/bits.h"
#include "samplers/hash.h"
#include "samplers/point.h"

namespace pmj {

// The generator matrices Cx, Cy of a 2D digital sequence over GF(2), each given by its
// columns: column k is the image of index bit k as a binary fraction (its most significant
// bit is the first digit).
//
// Samples are computed in the bit-reversed domain, where nested scrambles are cheap (see
// bits.h). Stored are Dx = reverse . Cx . reverse and Dy likewise, side by side in 64-bit
// words of four byte tables, so that both reversed coordinates of index j cost four
// lookups: reversed_product(reverse(j)) = reverse(Cx j) << 32 | reverse(Cy j).
class DigitalMatrices {
 public:
  constexpr DigitalMatrices(const std::array<uint32_t, 32>& x_columns,
                            const std::array<uint32_t, 32>& y_columns) {
    for (int byte = 0; byte < 4; ++byte)
      for (uint32_t v = 0; v < 256; ++v) {
        uint64_t image = 0;
        for (int bit = 0; bit < 8; ++bit)
          if (v & (1u << bit)) {
            int column = 31 - (8 * byte + bit);
            image ^= uint64_t(reverse_bits(x_columns[column])) << 32 |
                     reverse_bits(y_columns[column]);
          }
        reversed_bytes_[256 * byte + v] = image;
      }
  }

  constexpr uint64_t reversed_product(uint32_t r) const {
    const auto& t = reversed_bytes_;
    return t[r & 0xff] ^ t[256 + ((r >> 8) & 0xff)] ^ t[512 + ((r >> 16) & 0xff)] ^
           t[768 + (r >> 24)];
  }
  // (Cx j, Cy j).
  constexpr std::array<uint32_t, 2> point(uint32_t j) const {
    uint64_t xy = reversed_product(reverse_bits(j));
    return {reverse_bits(uint32_t(xy >> 32)), reverse_bits(uint32_t(xy))};
  }

 private:
  std::array<uint64_t, 4 * 256> reversed_bytes_{};
};

namespace detail {

// Sobol' dimension 0 is the van der Corput sequence (the identity, bit-reversed).
constexpr std::array<uint32_t, 32> sobol0_columns() {
  std::array<uint32_t, 32> c{};
  for (int k = 0; k < 32; ++k) c[k] = 0x80000000u >> k;
  return c;
}

// Sobol' dimension 1: the upper-triangular Pascal matrix mod 2.
constexpr std::array<uint32_t, 32> sobol1_columns() {
  std::array<uint32_t, 32> c{};
  c[0] = 0x80000000u;
  for (int k = 1; k < 32; ++k) c[k] = c[k - 1] ^ (c[k - 1] >> 1);
  return c;
}

// pmj02: entry (row r, column j) is the unsigned Stirling number of the first kind
// [j + offset, r + offset] mod 2, with offset 0 for x and 1 for y (Helmer et al. 2021).
// The recurrence [n, k] = [n-1, k-1] + (n-1) [n-1, k] is evaluated mod 2.
constexpr std::array<uint32_t, 32> stirling_columns(int offset) {
  constexpr int n_max = 34;
  std::array<std::array<uint8_t, n_max>, n_max> s{};
  s[0][0] = 1;
  for (int n = 1; n < n_max; ++n)
    for (int k = 1; k <= n; ++k) s[n][k] = uint8_t((s[n - 1][k - 1] + (n - 1) * s[n - 1][k]) & 1);
  std::array<uint32_t, 32> c{};
  for (int j = 0; j < 32; ++j)
    for (int r = 0; r <= j; ++r)
      if (s[j + offset][r + offset]) c[j] |= 0x80000000u >> r;
  return c;
}

}  // namespace detail

inline constexpr DigitalMatrices sobol_matrices{detail::sobol0_columns(), detail::sobol1_columns()};
inline constexpr DigitalMatrices pmj02_matrices{detail::stirling_columns(0),
                                                detail::stirling_columns(1)};

// Seeds of one pattern of a base-2 sequence, from (sequence seed, domain, dimension pair).
struct Base2PatternSeeds {
  uint32_t index, x, y;

  static Base2PatternSeeds derive(uint64_t key_of_seed, uint64_t domain, uint32_t dimension) {
    uint64_t a = pattern_key(domain_key(key_of_seed, domain), dimension);
    // A third word from a second multiply-xorshift of the key.
    uint64_t b = (a ^ (a >> 29)) * 0xbf58476d1ce4e5b9ull;
    return {high_word(a), low_word(a), high_word(b)};
  }
  // The pattern's sample i is sample shuffled(i) of the underlying sequence. Aligned blocks
  // of 2^m indices map to aligned blocks, so a pattern's power-of-two prefixes and blocks
  // are blocks of the underlying sequence.
  uint32_t shuffled(uint32_t i) const { return nested_uniform_scramble(i, index); }
  // The same index, bit-reversed: reverse(shuffled(i)).
  uint32_t reversed_shuffled(uint32_t i) const {
    return laine_karras_permutation(reverse_bits(i), index);
  }
};

enum class DigitRandomisation { rotation, digit_xor, owen };

struct DigitalSequenceKind {
  std::string_view name;
  std::string_view summary;
  const DigitalMatrices& matrices;
  DigitRandomisation randomisation;
};

template <const DigitalSequenceKind& Kind>
class DigitalSequence {
 public:
  static constexpr std::string_view name = Kind.name;
  static constexpr std::string_view summary = Kind.summary;

  // The unrandomised point of index j, as binary fractions.
  static constexpr std::array<uint32_t, 2> digital_point(uint32_t j) {
    return Kind.matrices.point(j);
  }

  static constexpr const DigitalMatrices& matrices = Kind.matrices;
  // Whether the randomisation maps dyadic intervals onto dyadic intervals (a rotation does
  // not), so that strata built into the unrandomised points survive it, and a digit xor of a
  // pattern keeps its strata.
  static constexpr bool keeps_dyadic_intervals = Kind.randomisation != DigitRandomisation::rotation;

  struct Pattern {
    Base2PatternSeeds seeds;
    bool ordered = false;  // sample i is point i of the sequence, not point shuffled(i)

    Point2 sample(uint32_t i) const {
      // Both coordinates, bit-reversed, in one word: x above, y below.
      uint64_t xy = Kind.matrices.reversed_product(ordered ? reverse_bits(i) : seeds.reversed_shuffled(i));
      uint64_t yx;  // the coordinates, y above, x below
      if constexpr (Kind.randomisation == DigitRandomisation::rotation) {
        yx = reverse_bits(xy);
        yx = uint64_t(uint32_t(yx >> 32) + seeds.y) << 32 | uint32_t(uint32_t(yx) + seeds.x);
      } else if constexpr (Kind.randomisation == DigitRandomisation::digit_xor) {
        yx = reverse_bits(xy) ^ (uint64_t(seeds.y) << 32 | seeds.x);
      } else {
        // nested_uniform_scramble(v) = reverse(laine_karras(reverse(v))): the coordinates are
        // already reversed, and one 64-bit reversal undoes both.
        yx = reverse_bits(uint64_t(laine_karras_permutation(uint32_t(xy >> 32), seeds.x)) << 32 |
                          laine_karras_permutation(uint32_t(xy), seeds.y));
      }
      return {to_unit_float(uint32_t(yx)), to_unit_float(uint32_t(yx >> 32))};
    }
    // sample(indices[k]) into out[k], vectorised (batched_draws.h).
    void sample(std::span<const uint32_t> indices, std::span<Point2> out) const {
      const batched::DigitalDraw draw{&Kind.matrices, seeds.index, seeds.x, seeds.y, ordered};
      if constexpr (Kind.randomisation == DigitRandomisation::rotation)
        batched::digital_rotation(draw, indices, out);
      else if constexpr (Kind.randomisation == DigitRandomisation::digit_xor)
        batched::digital_xor(draw, indices, out);
      else
        batched::digital_owen(draw, indices, out);
    }
    // The class of the underlying index. A pattern's prefix of 2^m samples is an aligned
    // block of the sequence: a digital shift of its first 2^m points whose class split is
    // the prefix's (possibly with A and B exchanged), and both the shift and the
    // randomisation keep every elementary-interval count, so each class keeps the
    // stratification it has in the sequence's own order.
    int sample_class(uint32_t i) const { return index_class(ordered ? i : seeds.shuffled(i)); }
  };

  explicit DigitalSequence(uint64_t seed) : seed_key_(seed_key(seed)) {}
  Pattern pattern(uint64_t domain, uint32_t dimension) const {
    return {Base2PatternSeeds::derive(seed_key_, domain, dimension)};
  }
  // The same randomisation of the values, with the sequence's own order: what pairings other
  // than `shuffled` read (pairing.h).
  Pattern ordered_pattern(uint64_t domain, uint32_t dimension) const {
    return {Base2PatternSeeds::derive(seed_key_, domain, dimension), true};
  }

 private:
  uint64_t seed_key_;
};

inline constexpr DigitalSequenceKind sobol_rot_kind{
    "sobol-rot", "Sobol' (0,2) with Cranley-Patterson rotation", sobol_matrices,
    DigitRandomisation::rotation};
inline constexpr DigitalSequenceKind sobol_xor_kind{
    "sobol-xor", "Sobol' (0,2) with random digit xor", sobol_matrices,
    DigitRandomisation::digit_xor};
inline constexpr DigitalSequenceKind sobol_owen_kind{
    "sobol-owen", "Sobol' (0,2) with nested uniform (Owen) scrambling", sobol_matrices,
    DigitRandomisation::owen};
inline constexpr DigitalSequenceKind pmj02_kind{
    "pmj02", "progressive multi-jittered (0,2), Helmer et al.'s construction", pmj02_matrices,
    DigitRandomisation::owen};

using SobolRotSequence = DigitalSequence<sobol_rot_kind>;
using SobolXorSequence = DigitalSequence<sobol_xor_kind>;
using SobolOwenSequence = DigitalSequence<sobol_owen_kind>;
using Pmj02Sequence = DigitalSequence<pmj02_kind>;

}  // namespace pmj
