// A sum of float samples whose value does not depend on the order they were added in, nor
// on how they were split between partial sums later added together: a 128-bit fixed-point
// integer with F fractional bits. Each sample is converted once (rounded to the nearest
// multiple of 2^-F, ties to even; exact when its last mantissa bit is at least 2^-F), and
// integer addition is exact and associative. This is what lets renders of disjoint sample
// ranges merge into the bits of one render (film/merge.h), in any order.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include <emmintrin.h>
#include <glm/glm.hpp>

namespace pmj {

__extension__ typedef __int128 int128_t;

// The largest magnitude a sample may have: beyond it a square, summed over 2^32 samples,
// could overflow the sums of squares (film.h). The renderer drops such samples as it drops
// non-finite ones.
constexpr float max_sample_magnitude = 0x1p31f;

template <int F>
class ExactSum {
 public:
  // Adds mantissa * 2^exponent (mantissa < 2^48), rounded to the sum's resolution; the
  // caller keeps the sample below max_sample_magnitude, so that the shift stays in range.
  void add_scaled(uint64_t mantissa, int exponent, bool negative) {
    const int shift = exponent + F;
    int128_t magnitude = 0;  // below half a unit when shifted past 63 bits
    if (shift >= 0) {
      magnitude = int128_t(mantissa) << shift;
    } else if (shift > -64) {
      const int drop = -shift;
      const uint64_t kept = mantissa >> drop, rest = mantissa & ((uint64_t(1) << drop) - 1);
      const uint64_t half = uint64_t(1) << (drop - 1);
      magnitude = kept + (rest > half || (rest == half && (kept & 1)));
    }
    bits_ += negative ? -magnitude : magnitude;
  }

  void add(float v) {
    if (add_as_double(double(v))) return;
    const auto [mantissa, exponent] = decompose(v);
    add_scaled(mantissa, exponent, std::signbit(v));
  }
  void add_square(float v) {
    if (add_as_double(double(v) * double(v))) return;  // 48 bits: exact
    const auto [mantissa, exponent] = decompose(v);
    add_scaled(mantissa * mantissa, 2 * exponent, false);
  }

  ExactSum& operator+=(const ExactSum& o) {
    bits_ += o.bits_;
    return *this;
  }
  bool operator==(const ExactSum&) const = default;

  // The nearest double (the conversion rounds once; the scaling is exact).
  double value() const { return std::ldexp(double(bits_), -F); }

  // As four 32-bit words, least significant first, for files.
  std::array<uint32_t, 4> words() const {
    const auto u = static_cast<unsigned __int128>(bits_);
    return {uint32_t(u), uint32_t(u >> 32), uint32_t(u >> 64), uint32_t(u >> 96)};
  }
  static ExactSum from_words(const std::array<uint32_t, 4>& w) {
    unsigned __int128 u = 0;
    for (int k = 3; k >= 0; --k) u = u << 32 | w[size_t(k)];
    ExactSum s;
    s.bits_ = static_cast<int128_t>(u);
    return s;
  }

 private:
  struct Parts {
    uint64_t mantissa;
    int exponent;  // |v| = mantissa * 2^exponent
  };
  // The common case, in a few instructions: x (exact, with at most 53 significant bits)
  // scaled by 2^F stays exact, and below 2^63 the conversion to an integer rounds it to the
  // nearest, ties to even, as add_scaled does (the default rounding mode, which nothing
  // here changes).
  bool add_as_double(double x) {
    const double scaled = x * std::ldexp(1.0, F);
    if (!(std::abs(scaled) < 0x1p63)) return false;
    bits_ += _mm_cvtsd_si64(_mm_set_sd(scaled));
    return true;
  }
  static Parts decompose(float v) {
    const uint32_t bits = std::bit_cast<uint32_t>(v);
    const int biased = int(bits >> 23 & 0xff);
    const uint64_t fraction = bits & 0x7fffff;
    if (biased == 0) return {fraction, -149};  // subnormal (or zero)
    return {fraction | 0x800000, biased - 150};
  }

  int128_t bits_ = 0;
};

// A colour's three sums.
template <int F>
struct ExactRgb {
  std::array<ExactSum<F>, 3> channel;

  void add(glm::vec3 v) {
    for (int c = 0; c < 3; ++c) channel[size_t(c)].add(v[c]);
  }
  void add_squares(glm::vec3 v) {
    for (int c = 0; c < 3; ++c) channel[size_t(c)].add_square(v[c]);
  }
  ExactRgb& operator+=(const ExactRgb& o) {
    for (size_t c = 0; c < 3; ++c) channel[c] += o.channel[c];
    return *this;
  }
  bool operator==(const ExactRgb&) const = default;
  glm::dvec3 value() const { return {channel[0].value(), channel[1].value(), channel[2].value()}; }
};

}  // namespace pmj
