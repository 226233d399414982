// A pixel's samples: the patterns of the pixel being rendered, read through the pairing's
// index maps and shifted by the screen-space mode. What the integrator draws every random
// decision from.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <new>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "samplers/hash.h"
#include "samplers/point.h"
#include "samplers/sequence.h"
#include "sampling/dimensions.h"
#include "sampling/pairing.h"
#include "sampling/sample_layout.h"
#include "sampling/screen_space.h"
#include "sampling/sequence_traits.h"

namespace pmj {

// Pixels are domains keyed by their coordinates, so a pixel keeps its samples whatever the
// resolution of the image around it.
inline uint64_t pixel_domain(int x, int y) { return uint64_t(uint32_t(y)) << 32 | uint32_t(x); }
// Domains of the screen-space modes' own patterns, apart from every pixel's.
inline uint64_t block_domain(int x, int y) { return uint64_t(1) << 63 | pixel_domain(x >> 2, y >> 2); }
constexpr uint64_t rotation_domain = ~uint64_t(0);

// How a dimension's pattern reads its points: in its own shuffled order, in the sequence's
// order (naive pairing; the pixel under stratified pairing), or through one of the
// stratified maps, which pair it with the pixel. Under stratified pairing the first light
// point and BSDF direction are the pixel's partners only when the pixel is drawn.
enum class Reading { shuffled, in_order, lens_map, time_map, light_map, bsdf_map };

constexpr Reading reading(Dimension dimension, uint32_t bounce, Pairing pairing, bool pixel_drawn) {
  if (pairing == Pairing::shuffled) return Reading::shuffled;
  const bool stratified = pairing == Pairing::stratified, first_bounce_partner = stratified && pixel_drawn && bounce == 0;
  switch (dimension) {
    case Dimension::pixel: return Reading::in_order;
    case Dimension::lens: return stratified ? Reading::lens_map : Reading::in_order;
    case Dimension::time: return stratified ? Reading::time_map : Reading::in_order;
    case Dimension::light: return first_bounce_partner ? Reading::light_map : Reading::shuffled;
    case Dimension::bsdf: return first_bounce_partner ? Reading::bsdf_map : Reading::shuffled;
    case Dimension::choices: return Reading::shuffled;
  }
  return Reading::shuffled;
}

// The dimension whose pattern splits the samples into the two classes: the one that varies
// most, the pixel's, or with the pixel fixed the first light point's (each pattern shuffles
// its own index, so one pattern's classes are not stratified in another's).
constexpr Dimension class_dimension(PixelSampling pixel) {
  switch (pixel) {
    case PixelSampling::box: return Dimension::pixel;
    case PixelSampling::centre: return Dimension::light;
  }
  return Dimension::pixel;
}

// Built on first use, one per tile and reused from pixel to pixel, so that a dimension never
// drawn costs nothing and starting a pixel costs clearing a mask rather than constructing 64
// patterns' worth of storage.
template <class S>
class PixelSampler {
  using Pattern = typename S::Pattern;
  static_assert(std::is_trivially_destructible_v<Pattern>);

 public:
  // `lens_drawn`: whether samples use the lens, which decides the stratified time map.
  explicit PixelSampler(const S& sequence, SampleLayout layout = {}, bool lens_drawn = false)
      : sequence_(sequence),
        layout_(layout),
        lens_drawn_(lens_drawn) {
    if (!supports_pairing<S>(layout.pairing) || !supports_screen_space<S>(layout.screen))
      throw std::invalid_argument(std::string(S::name) + " supports neither pairing '" +
                                  std::string(pairing_name(layout.pairing)) + "' nor screen space '" +
                                  std::string(screen_space_name(layout.screen)) + "'");
    if constexpr (OrderedSequence<S>)
      if (layout.pairing == Pairing::stratified) orders_ = &StratifiedOrders::get(S::matrices);
    if (layout.screen == ScreenSpace::blue_noise) mask_ = &BlueNoiseMask::get();
  }
  void start_pixel(int x, int y) { x_ = x, y_ = y, domain_ = pixel_domain(x, y), made_ = 0; }
  void start(uint32_t index) { index_ = index; }

  Point2 get(Dimension dimension, uint32_t bounce = 0) {
    const uint32_t pair = pair_index(dimension, bounce);
    // Pairs past the cache (bounces past 20) are read plainly: shuffled, with no screen-space
    // shift; they matter little, and keeping them uncached costs a pattern per draw.
    if (pair >= cached) return sequence_.pattern(domain_, pair).sample(index_);
    Point2 p = pattern(dimension, bounce, pair).sample(paired_index(pair));
    if (layout_.screen == ScreenSpace::independent) return p;
    return {from_fixed(to_fixed(p.x) ^ shifts_[pair][0]), from_fixed(to_fixed(p.y) ^ shifts_[pair][1])};
  }
  // What start(indices[k]) and get(dimension, bounce) give, for every k at once: the
  // pattern's batched draw (vectorised for the hot sequences), through the same index map and
  // digit xor. out.size() must be indices.size().
  void get(Dimension dimension, uint32_t bounce, std::span<const uint32_t> indices, std::span<Point2> out) {
    const uint32_t pair = pair_index(dimension, bounce);
    if (pair >= cached) {
      sequence_.pattern(domain_, pair).sample(indices, out);
      return;
    }
    const Pattern& p = pattern(dimension, bounce, pair);
    if (const IndexMap* map = maps_[pair]) {
      // A chunk at a time, so that no batch needs the heap.
      std::array<uint32_t, 256> mapped;
      for (size_t k = 0; k < indices.size(); k += mapped.size()) {
        const size_t n = std::min(mapped.size(), indices.size() - k);
        for (size_t m = 0; m < n; ++m) mapped[m] = (*map)(indices[k + m]);
        p.sample(std::span(mapped).first(n), out.subspan(k, n));
      }
    } else {
      p.sample(indices, out);
    }
    if (layout_.screen == ScreenSpace::independent) return;
    const auto [x_shift, y_shift] = shifts_[pair];
    for (Point2& q : out) q = {from_fixed(to_fixed(q.x) ^ x_shift), from_fixed(to_fixed(q.y) ^ y_shift)};
  }
  // The class of the sample: the split adaptive sampling relies on.
  int sample_class() {
    const Dimension dimension = class_dimension(layout_.pixel);
    const uint32_t pair = pair_index(dimension);
    return pattern(dimension, 0, pair).sample_class(paired_index(pair));
  }

 private:
  static constexpr uint32_t cached = 64;  // the bits of made_
  // A pattern is constructed in place when made_ says it is missing. The bytes are zeroed
  // once per tile, which costs nothing per pixel and lets the compiler see no uninitialised
  // read through the mask.
  union Slot {
    Slot() : raw{} {}
    std::array<unsigned char, sizeof(Pattern)> raw;
    Pattern pattern;
  };

  const IndexMap* map_of(Reading r) const {
    switch (r) {
      case Reading::shuffled:
      case Reading::in_order: return nullptr;
      case Reading::lens_map: return &orders_->lens_map();
      case Reading::time_map: return &orders_->time_map(lens_drawn_);
      case Reading::light_map: return &orders_->light_map();
      case Reading::bsdf_map: return &orders_->bsdf_map();
    }
    return nullptr;
  }

  Pattern make_pattern(Reading r, uint32_t pair) const {
    if constexpr (OrderedSequence<S>)
      if (r != Reading::shuffled) return sequence_.ordered_pattern(domain_, pair);
    return sequence_.pattern(domain_, pair);
  }

  // Sample values are multiples of 2^-24 (bits.h), exact in both directions.
  static uint32_t to_fixed(float v) { return uint32_t(v * 0x1p24f); }
  static float from_fixed(uint32_t v) { return float(v) * 0x1p-24f; }

  // Where the screen-space mode puts this pixel's first sample of the pattern.
  std::array<uint32_t, 2> first_sample_target(uint32_t pair) {
    if (layout_.screen == ScreenSpace::blocks) {
      Point2 t = sequence_.pattern(block_domain(x_, y_), pair).sample(uint32_t((y_ & 3) * 4 + (x_ & 3)));
      return {to_fixed(t.x), to_fixed(t.y)};
    }
    // The mask read at two offsets per pattern, the ranks' cells' centres, rotated by the
    // sequence's own random point for the pattern.
    uint64_t h = mix64(0x6f66667365747321ull + pair);
    auto rank = [&](int shift) {
      return mask_->rank(uint32_t(x_) + uint32_t(h >> shift & 63), uint32_t(y_) + uint32_t(h >> (shift + 6) & 63));
    };
    // The same for every pixel: made once per tile.
    if (!(rotations_made_ >> pair & 1)) {
      rotations_[pair] = sequence_.pattern(rotation_domain, pair).sample(0);
      rotations_made_ |= uint64_t(1) << pair;
    }
    const Point2 rotation = rotations_[pair];
    constexpr int cell_bits = 24 - 2 * BlueNoiseMask::log2_size;
    return {((rank(0) << cell_bits | 1u << (cell_bits - 1)) + to_fixed(rotation.x)) & 0xffffffu,
            ((rank(12) << cell_bits | 1u << (cell_bits - 1)) + to_fixed(rotation.y)) & 0xffffffu};
  }

  uint32_t paired_index(uint32_t pair) const { return maps_[pair] ? (*maps_[pair])(index_) : index_; }

  const Pattern& pattern(Dimension dimension, uint32_t bounce, uint32_t pair) {
    if (!(made_ >> pair & 1)) {
      const Reading r = reading(dimension, bounce, layout_.pairing, layout_.pixel == PixelSampling::box);
      new (&slots_[pair].pattern) Pattern(make_pattern(r, pair));
      maps_[pair] = orders_ ? map_of(r) : nullptr;
      made_ |= uint64_t(1) << pair;
      if (layout_.screen != ScreenSpace::independent) {
        // The digit xor that takes the pattern's first point to the target.
        Point2 first = slots_[pair].pattern.sample(0);
        auto target = first_sample_target(pair);
        shifts_[pair] = {target[0] ^ to_fixed(first.x), target[1] ^ to_fixed(first.y)};
      }
    }
    return slots_[pair].pattern;
  }

  const S& sequence_;
  SampleLayout layout_;
  bool lens_drawn_;
  const StratifiedOrders* orders_ = nullptr;
  const BlueNoiseMask* mask_ = nullptr;
  int x_ = 0, y_ = 0;
  uint64_t domain_ = 0, made_ = 0;
  uint32_t index_ = 0;
  std::array<Slot, cached> slots_;
  std::array<const IndexMap*, cached> maps_{};  // the stratified map a pattern reads through, if any
  std::array<std::array<uint32_t, 2>, cached> shifts_{};  // the screen-space mode's digit xors
  uint64_t rotations_made_ = 0;
  std::array<Point2, cached> rotations_{};
};

}  // namespace pmj
