// Highway compiles this file once per instruction set (foreach_target.h re-includes it) and
// the functions after HWY_ONCE pick the best the CPU runs. Each kernel repeats, lane by lane,
// the scalar code it stands for (digital.h, progressive_jittered.h, random.h, bits.h, hash.h):
// a change there must be made here too, and tests/unit/test_batched_draws.cpp compares the
// two on every instruction set.
#include <algorithm>
#include <array>
#include <cassert>

#include "samplers/batched_draws.h"
#include "samplers/bits.h"
#include "samplers/digital.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "samplers/batched_draws.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace pmj::batched {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// The padded last group's size: the most 32-bit lanes of this target.
constexpr size_t max_lanes = HWY_MAX_BYTES / sizeof(uint32_t);

// Draws the batch a vector at a time: `group(in, out)` draws Lanes(d) points. The last,
// partial group goes through padded copies, so that no lane reads or writes past the spans.
template <class D, class Group>
HWY_INLINE void in_groups(D d, const uint32_t* indices, size_t count, Point2* out, Group group) {
  const size_t lanes = hn::Lanes(d);
  size_t k = 0;
  for (; k + lanes <= count; k += lanes) group(indices + k, out + k);
  if (k == count) return;
  uint32_t padded_indices[max_lanes] = {};
  Point2 padded_out[max_lanes];
  std::copy(indices + k, indices + count, padded_indices);
  group(padded_indices, padded_out);
  std::copy(padded_out, padded_out + (count - k), out + k);
}

// bits.h's reverse_bits: the bytes swapped, then each byte's nibbles looked up reversed and
// exchanged. HWY_SCALAR's single lane holds 4 bytes, too few for a 16-entry byte table.
template <class D>
HWY_INLINE hn::Vec<D> reverse_bits(D d, hn::Vec<D> v) {
#if HWY_TARGET == HWY_SCALAR
  return hn::Set(d, pmj::reverse_bits(hn::GetLane(v)));
#else
  const hn::Repartition<uint8_t, D> d8;
  alignas(16) static constexpr uint8_t byte_swap[16] = {3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12};
  alignas(16) static constexpr uint8_t reversed[16] = {0x0, 0x8, 0x4, 0xc, 0x2, 0xa, 0x6, 0xe,
                                                       0x1, 0x9, 0x5, 0xd, 0x3, 0xb, 0x7, 0xf};
  alignas(16) static constexpr uint8_t reversed_up[16] = {0x00, 0x80, 0x40, 0xc0, 0x20, 0xa0, 0x60, 0xe0,
                                                          0x10, 0x90, 0x50, 0xd0, 0x30, 0xb0, 0x70, 0xf0};
  const auto bytes = hn::TableLookupBytes(v, hn::LoadDup128(d8, byte_swap));
  const auto low = hn::And(bytes, hn::Set(d8, uint8_t(0x0f)));
  const auto high = hn::BitCast(d8, hn::And(hn::ShiftRight<4>(hn::BitCast(d, bytes)), hn::Set(d, 0x0f0f0f0fu)));
  return hn::BitCast(d, hn::Or(hn::TableLookupBytes(hn::LoadDup128(d8, reversed_up), low),
                               hn::TableLookupBytes(hn::LoadDup128(d8, reversed), high)));
#endif
}

// bits.h's laine_karras_permutation, step for step.
template <class D>
HWY_INLINE hn::Vec<D> laine_karras(D d, hn::Vec<D> x, uint32_t seed) {
  x = hn::Xor(x, hn::Mul(x, hn::Set(d, 0x3d20adeau)));
  x = hn::Add(x, hn::Set(d, seed));
  x = hn::Mul(x, hn::Set(d, (seed >> 16) | 1u));
  x = hn::Xor(x, hn::Mul(x, hn::Set(d, 0x05526c56u)));
  return hn::Xor(x, hn::Mul(x, hn::Set(d, 0x53a22864u)));
}

template <class D>
HWY_INLINE hn::Vec<D> nested_uniform(D d, hn::Vec<D> x, uint32_t seed) {
  return reverse_bits(d, laine_karras(d, reverse_bits(d, x), seed));
}

// lookup(lane) for every lane: a pair of words, returned as two vectors. Lane by lane
// rather than by the hardware's gathers: on the EPYC (Zen 3) this was measured on, an AVX2
// gather of four 64-bit words took 3.4 ns against 0.4 ns a load, the digital kernels ran 4%
// faster this way, and the lookups stay the scalar code's own, on every target alike.
template <class D, class Lookup>
HWY_INLINE void look_up(D d, hn::Vec<D> v, Lookup lookup, hn::Vec<D>& first, hn::Vec<D>& second) {
  HWY_ALIGN uint32_t lanes[max_lanes], firsts[max_lanes], seconds[max_lanes];
  hn::Store(v, d, lanes);
  for (size_t l = 0; l < hn::Lanes(d); ++l) {
    const std::array<uint32_t, 2> words = lookup(lanes[l]);
    firsts[l] = words[0], seconds[l] = words[1];
  }
  first = hn::Load(d, firsts);
  second = hn::Load(d, seconds);
}

// bits.h's to_unit_float: below 2^24 after the shift, the conversion is exact.
template <class D>
HWY_INLINE void store_points(D, hn::Vec<D> x, hn::Vec<D> y, Point2* out) {
  static_assert(sizeof(Point2) == 2 * sizeof(float));
  const hn::Rebind<float, D> df;
  const hn::RebindToSigned<D> di;
  auto unit = [&](hn::Vec<D> v) {
    return hn::Mul(hn::ConvertTo(df, hn::BitCast(di, hn::ShiftRight<8>(v))), hn::Set(df, 0x1p-24f));
  };
  hn::StoreInterleaved2(unit(x), unit(y), df, &out->x);
}

enum class Values { rotation, digit_xor, owen };

// digital.h's DigitalSequence::Pattern::sample.
template <Values R>
void digital(const DigitalDraw& draw, const uint32_t* indices, size_t count, Point2* out) {
  const hn::ScalableTag<uint32_t> d;
  const DigitalMatrices& matrices = *draw.matrices;
  // The scalar lookups themselves.
  auto product = [&](uint32_t r) {
    const uint64_t xy = matrices.reversed_product(r);
    return std::array<uint32_t, 2>{uint32_t(xy >> 32), uint32_t(xy)};
  };
  in_groups(d, indices, count, out, [&](const uint32_t* in, Point2* o) {
    auto r = reverse_bits(d, hn::LoadU(d, in));
    if (!draw.ordered) r = laine_karras(d, r, draw.index_seed);
    hn::Vec<decltype(d)> rx, ry;  // the coordinates, bit-reversed
    look_up(d, r, product, rx, ry);
    if constexpr (R == Values::rotation) {
      store_points(d, hn::Add(reverse_bits(d, rx), hn::Set(d, draw.x_seed)),
                   hn::Add(reverse_bits(d, ry), hn::Set(d, draw.y_seed)), o);
    } else if constexpr (R == Values::digit_xor) {
      store_points(d, hn::Xor(reverse_bits(d, rx), hn::Set(d, draw.x_seed)),
                   hn::Xor(reverse_bits(d, ry), hn::Set(d, draw.y_seed)), o);
    } else {
      store_points(d, reverse_bits(d, laine_karras(d, rx, draw.x_seed)),
                   reverse_bits(d, laine_karras(d, ry, draw.y_seed)), o);
    }
  });
}

void DigitalRotation(const DigitalDraw& draw, const uint32_t* indices, size_t count, Point2* out) {
  digital<Values::rotation>(draw, indices, count, out);
}
void DigitalXor(const DigitalDraw& draw, const uint32_t* indices, size_t count, Point2* out) {
  digital<Values::digit_xor>(draw, indices, count, out);
}
void DigitalOwen(const DigitalDraw& draw, const uint32_t* indices, size_t count, Point2* out) {
  digital<Values::owen>(draw, indices, count, out);
}

// progressive_jittered.h's Pattern::sample for pj and pmj, in the first table.
void JitteredOwen(const JitteredDraw& draw, const uint32_t* indices, size_t count, Point2* out) {
  const hn::ScalableTag<uint32_t> d;
  const int low = 32 - int(draw.log2_size);
  const auto in_table = hn::Set(d, (1u << draw.log2_size) - 1);
  auto point = [&](uint32_t j) { return draw.table[j]; };
  in_groups(d, indices, count, out, [&](const uint32_t* in, Point2* o) {
    auto j = hn::And(hn::LoadU(d, in), in_table);
    if (draw.shuffle_seed) j = hn::ShiftRightSame(nested_uniform(d, hn::ShiftLeftSame(j, low), draw.shuffle_seed), low);
    hn::Vec<decltype(d)> x, y;
    look_up(d, j, point, x, y);
    store_points(d, nested_uniform(d, x, draw.x_seed), nested_uniform(d, y, draw.y_seed), o);
  });
}

// x * c mod 2^64. Below AVX-512 x86 has no 64-bit multiply: from 32-bit products,
// (x_hi 2^32 + x_lo) c = x_lo c_lo + (x_hi c_lo + x_lo c_hi) 2^32 mod 2^64.
template <class D>
HWY_INLINE hn::Vec<D> multiply([[maybe_unused]] D d, hn::Vec<D> x, uint64_t c) {
#if HWY_TARGET == HWY_SCALAR || (HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3)
  return hn::Mul(x, hn::Set(d, c));
#else
  const hn::Repartition<uint32_t, D> d32;
  const auto c_low = hn::Set(d32, uint32_t(c)), c_high = hn::Set(d32, uint32_t(c >> 32));
  const auto x32 = hn::BitCast(d32, x);
  const auto cross = hn::Add(hn::MulEven(hn::BitCast(d32, hn::ShiftRight<32>(x)), c_low), hn::MulEven(x32, c_high));
  return hn::Add(hn::MulEven(x32, c_low), hn::ShiftLeft<32>(cross));
#endif
}

// hash.h's mix64.
template <class D>
HWY_INLINE hn::Vec<D> mix64(D d, hn::Vec<D> x) {
  x = hn::Xor(x, hn::ShiftRight<30>(x));
  x = multiply(d, x, 0xbf58476d1ce4e5b9ull);
  x = hn::Xor(x, hn::ShiftRight<27>(x));
  x = multiply(d, x, 0x94d049bb133111ebull);
  return hn::Xor(x, hn::ShiftRight<31>(x));
}

// random.h's RandomSequence::Pattern::sample, a sample to a 64-bit lane.
void RandomHash(uint64_t key, const uint32_t* indices, size_t count, Point2* out) {
  const hn::ScalableTag<uint64_t> d;
  const hn::Rebind<uint32_t, decltype(d)> d32;
  in_groups(d, indices, count, out, [&](const uint32_t* in, Point2* o) {
    const auto i = hn::PromoteTo(d, hn::LoadU(d32, in));
    const auto bits = mix64(d, hn::Xor(hn::Set(d, key), multiply(d, i, 0xd1b54a32d192ed03ull)));
    store_points(d32, hn::TruncateTo(d32, hn::ShiftRight<32>(bits)), hn::TruncateTo(d32, bits), o);
  });
}

int64_t CurrentTarget() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace pmj::batched
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace pmj::batched {

HWY_EXPORT(DigitalRotation);
HWY_EXPORT(DigitalXor);
HWY_EXPORT(DigitalOwen);
HWY_EXPORT(JitteredOwen);
HWY_EXPORT(RandomHash);
HWY_EXPORT(CurrentTarget);

void digital_rotation(const DigitalDraw& draw, std::span<const uint32_t> indices, std::span<Point2> out) {
  assert(out.size() == indices.size());
  HWY_DYNAMIC_DISPATCH(DigitalRotation)(draw, indices.data(), indices.size(), out.data());
}

void digital_xor(const DigitalDraw& draw, std::span<const uint32_t> indices, std::span<Point2> out) {
  assert(out.size() == indices.size());
  HWY_DYNAMIC_DISPATCH(DigitalXor)(draw, indices.data(), indices.size(), out.data());
}

void digital_owen(const DigitalDraw& draw, std::span<const uint32_t> indices, std::span<Point2> out) {
  assert(out.size() == indices.size());
  HWY_DYNAMIC_DISPATCH(DigitalOwen)(draw, indices.data(), indices.size(), out.data());
}

void jittered_owen(const JitteredDraw& draw, std::span<const uint32_t> indices, std::span<Point2> out) {
  assert(out.size() == indices.size());
  HWY_DYNAMIC_DISPATCH(JitteredOwen)(draw, indices.data(), indices.size(), out.data());
}

void random_hash(uint64_t key, std::span<const uint32_t> indices, std::span<Point2> out) {
  assert(out.size() == indices.size());
  HWY_DYNAMIC_DISPATCH(RandomHash)(key, indices.data(), indices.size(), out.data());
}

std::vector<int64_t> targets() { return hwy::SupportedAndGeneratedTargets(); }

void use_target(int64_t target) { hwy::SetSupportedTargetsForTest(target); }

int64_t current_target() { return HWY_DYNAMIC_DISPATCH(CurrentTarget)(); }

std::string_view target_name(int64_t target) { return hwy::TargetName(target); }

}  // namespace pmj::batched
#endif  // HWY_ONCE
