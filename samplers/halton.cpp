#include "samplers/halton.h"

#include <algorithm>
#include <array>
#include <type_traits>

namespace pmj {

namespace {

constexpr int base_count = 2 * halton_dimension_pairs;

// What expanding a fraction in one base needs.
struct Base {
  uint32_t base = 0;
  int digits = 0;          // smallest k with base^k >= 2^33: covers every index and 32 bits
  uint64_t scale = 1;      // base^digits
  int cell_digits = 0;     // largest k with base^k < 2^24
  uint64_t cell_scale = 1; // base^cell_digits
};

constexpr std::array<Base, base_count> make_bases() {
  std::array<Base, base_count> bases{};
  uint32_t candidate = 2;
  for (auto& b : bases) {
    for (;; ++candidate) {
      bool prime = true;
      for (uint32_t d = 2; d * d <= candidate; ++d) prime = prime && candidate % d != 0;
      if (prime) break;
    }
    b.base = candidate++;
    while (b.scale < (uint64_t(1) << 33)) b.scale *= b.base, ++b.digits;
    while (b.cell_scale * b.base < (uint64_t(1) << 24)) b.cell_scale *= b.base, ++b.cell_digits;
  }
  return bases;
}

constexpr std::array<Base, base_count> bases = make_bases();

// The fraction 0.d0 d1 d2 ... in base b, as a 32-bit binary fraction. A float keeps 24
// bits, and rounding down to a multiple of 2^-24 can carry a value below a boundary k/b^j
// it lies just above. Cells of b^-cell_digits are wider than 2^-24, so each contains a
// multiple of 2^-24: lifting the result to the first one in its cell keeps every stratum
// up to that depth exact after conversion to float.
template <class DigitAt>
uint32_t fraction(const Base& b, DigitAt digit_at) {
  uint64_t value = 0, cell = 0;
  for (int k = 0; k < b.digits; ++k) {
    value = value * b.base + digit_at(k);
    if (k + 1 == b.cell_digits) cell = value;
  }
  auto f = uint32_t((static_cast<unsigned __int128>(value) << 32) / b.scale);
  auto first_in_cell = uint32_t(((cell << 24) + b.cell_scale - 1) / b.cell_scale);
  return std::max(f >> 8, first_in_cell) << 8 | (f & 0xff);
}

// Wellons' lowbias32: a cheap, well-mixing 32-bit hash for choosing digit permutations.
constexpr uint32_t lowbias32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

}  // namespace

// The digit loops, with the base a compile-time constant where it is small so that the
// divisions become multiplications.
template <class Digits>
uint32_t with_base(const Base& b, uint64_t n, Digits digits) {
  switch (b.base) {
    case 3: return digits(std::integral_constant<uint32_t, 3>(), n);
    case 5: return digits(std::integral_constant<uint32_t, 5>(), n);
    case 7: return digits(std::integral_constant<uint32_t, 7>(), n);
    default: return digits(b.base, n);
  }
}

uint32_t radical_inverse(uint32_t base_index, uint64_t n) {
  // Base-2 digits above bit 31 lie below 2^-32: only the low word matters.
  if (base_index == 0) return reverse_bits(uint32_t(n));
  const Base& b = bases[base_index];
  return with_base(b, n, [&b](auto base, uint64_t m) {
    return fraction(b, [&](int) {
      auto d = uint32_t(m % base);
      m /= base;
      return d;
    });
  });
}

// Digit k is mapped by d -> (a d + c) mod b, with a != 0 and c drawn from a hash of the
// seed and of the original digits 0..k-1: the node of the base-b tree the point lies in.
// Digits past those of n are zero before scrambling and random after it. In base 2 this is
// the bitwise nested uniform scramble.
uint32_t scrambled_radical_inverse(uint32_t base_index, uint64_t n, uint32_t seed) {
  if (base_index == 0) return nested_uniform_scramble(reverse_bits(uint32_t(n)), seed);
  const Base& b = bases[base_index];
  return with_base(b, n, [&b, seed](auto base, uint64_t m) {
    uint32_t node = lowbias32(seed);
    return fraction(b, [&](int) {
      auto d = uint32_t(m % base);
      m /= base;
      uint32_t h = lowbias32(node), h2 = lowbias32(h);
      uint32_t a = 1 + uint32_t((uint64_t(h) * (b.base - 1)) >> 32);
      uint32_t c = uint32_t((uint64_t(h2) * b.base) >> 32);
      node = lowbias32(node ^ (0x9e3779b9u * (d + 1)));
      return uint32_t((uint64_t(a) * d + c) % base);
    });
  });
}

}  // namespace pmj
