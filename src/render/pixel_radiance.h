// A pixel's samples and the radiance of one of them: what every renderer pass does per
// sample, shared with the benchmarks that take it apart.
#pragma once

#include <array>
#include <cstdint>
#include <new>
#include <type_traits>

#include "camera_rays.h"
#include "integrator.h"
#include "pairing.h"
#include "screen_space.h"
#include "sequence.h"

namespace pmj {

// How a sample picks its position in the pixel: drawn from the pixel dimension (the box
// filter's pixel integral), or always the centre, so that only the other dimensions vary
// (the seed's area-light experiments).
enum class PixelSampling { box, centre };

// Which dimensions a sample draws, how the pixel, lens and time patterns are paired, and how
// pixels' first samples relate across the screen.
struct SampleLayout {
  PixelSampling pixel = PixelSampling::box;
  Pairing pairing = Pairing::shuffled;
  ScreenSpace screen = ScreenSpace::independent;
};

// Sequences that can read their points in their own order, and so be paired other than
// shuffled (pairing.h).
template <class S>
concept OrderedSequence = requires(const S& s) { s.ordered_pattern(0, 0); };

// Whether the sequence can be paired that way; `stratified` also needs a randomisation that
// keeps the strata.
bool supports_pairing(const Sequence& sequence, Pairing pairing);
// What the command line uses unless told: stratified where the sequence supports it.
Pairing default_pairing(const Sequence& sequence);

// Whether the sequence's patterns keep their strata under a digit xor, as screen-space modes
// other than `independent` need.
bool supports_screen_space(const Sequence& sequence, ScreenSpace screen);

// Pixels are domains keyed by their coordinates, so a pixel keeps its samples whatever the
// resolution of the image around it.
inline uint64_t pixel_domain(int x, int y) { return uint64_t(uint32_t(y)) << 32 | uint32_t(x); }
// Domains of the screen-space modes' own patterns, apart from every pixel's.
inline uint64_t block_domain(int x, int y) { return uint64_t(1) << 63 | pixel_domain(x >> 2, y >> 2); }
constexpr uint64_t rotation_domain = ~uint64_t(0);

// The patterns of the pixel being rendered, built on first use: a dimension never drawn
// costs nothing. One per tile, reused from pixel to pixel, so that starting a pixel costs
// clearing a mask rather than constructing 64 patterns' worth of storage.
template <class S>
class PixelSamples {
  using Pattern = typename S::Pattern;
  static_assert(std::is_trivially_destructible_v<Pattern>);

 public:
  // `lens_drawn`: whether samples use the lens, which decides the stratified time order.
  explicit PixelSamples(const S& sequence, SampleLayout layout = {}, bool lens_drawn = false)
      : sequence_(sequence),
        pairing_(layout.pairing),
        screen_(layout.screen),
        pixel_drawn_(layout.pixel == PixelSampling::box),
        lens_drawn_(lens_drawn) {
    if constexpr (OrderedSequence<S>)
      if (pairing_ == Pairing::stratified) orders_ = &StratifiedOrders::get(S::matrices);
    if (screen_ == ScreenSpace::blue_noise) mask_ = &BlueNoiseMask::get();
  }
  void start_pixel(int x, int y) { x_ = x, y_ = y, domain_ = pixel_domain(x, y), made_ = 0; }
  void start(uint32_t index) { index_ = index; }
  Point2 get(uint32_t dimension) {
    // Pairs past the cache (bounces past 20) are read plainly: shuffled, with no screen-space
    // shift; they matter little, and keeping them uncached costs a pattern per draw.
    if (dimension >= cached) return sequence_.pattern(domain_, dimension).sample(index_);
    Point2 p = pattern(dimension).sample(paired_index(dimension));
    if (screen_ == ScreenSpace::independent) return p;
    return {from_fixed(to_fixed(p.x) ^ shifts_[dimension][0]), from_fixed(to_fixed(p.y) ^ shifts_[dimension][1])};
  }
  // The class of the sample by the pattern of `dimension`: the split adaptive sampling
  // relies on.
  int sample_class(uint32_t dimension) { return pattern(dimension).sample_class(paired_index(dimension)); }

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

  // The patterns naive and stratified pairing read in order (or through an order).
  bool paired(uint32_t dimension) const {
    if (dimension == dimensions::pixel || dimension == dimensions::lens || dimension == dimensions::time) return true;
    return orders_ && pixel_drawn_ && (dimension == dimensions::light(0) || dimension == dimensions::bsdf(0));
  }

  Pattern make_pattern(uint32_t dimension) const {
    if constexpr (OrderedSequence<S>)
      if (pairing_ != Pairing::shuffled && paired(dimension)) return sequence_.ordered_pattern(domain_, dimension);
    return sequence_.pattern(domain_, dimension);
  }

  // Sample values are multiples of 2^-24 (bits.h), exact in both directions.
  static uint32_t to_fixed(float v) { return uint32_t(v * 0x1p24f); }
  static float from_fixed(uint32_t v) { return float(v) * 0x1p-24f; }

  // Where the screen-space mode puts this pixel's first sample of the dimension.
  std::array<uint32_t, 2> first_sample_target(uint32_t dimension) {
    if (screen_ == ScreenSpace::blocks) {
      Point2 t = sequence_.pattern(block_domain(x_, y_), dimension).sample(uint32_t((y_ & 3) * 4 + (x_ & 3)));
      return {to_fixed(t.x), to_fixed(t.y)};
    }
    // The mask read at two offsets per dimension, the ranks' cells' centres, rotated by the
    // sequence's own random point for the dimension.
    uint64_t h = mix64(0x6f66667365747321ull + dimension);
    auto rank = [&](int shift) {
      return mask_->rank(uint32_t(x_) + uint32_t(h >> shift & 63), uint32_t(y_) + uint32_t(h >> (shift + 6) & 63));
    };
    // The same for every pixel: made once per tile.
    if (!(rotations_made_ >> dimension & 1)) {
      rotations_[dimension] = sequence_.pattern(rotation_domain, dimension).sample(0);
      rotations_made_ |= uint64_t(1) << dimension;
    }
    const Point2 rotation = rotations_[dimension];
    constexpr int cell_bits = 24 - 2 * BlueNoiseMask::log2_size;
    return {((rank(0) << cell_bits | 1u << (cell_bits - 1)) + to_fixed(rotation.x)) & 0xffffffu,
            ((rank(12) << cell_bits | 1u << (cell_bits - 1)) + to_fixed(rotation.y)) & 0xffffffu};
  }

  uint32_t paired_index(uint32_t dimension) const {
    if (orders_) {
      if (dimension == dimensions::lens) return orders_->lens(index_);
      if (dimension == dimensions::time) return orders_->time(index_, lens_drawn_);
      if (pixel_drawn_ && dimension == dimensions::light(0)) return orders_->light(index_);
      if (pixel_drawn_ && dimension == dimensions::bsdf(0)) return orders_->bsdf(index_);
    }
    return index_;
  }

  const Pattern& pattern(uint32_t dimension) {
    if (!(made_ >> dimension & 1)) {
      new (&slots_[dimension].pattern) Pattern(make_pattern(dimension));
      made_ |= uint64_t(1) << dimension;
      if (screen_ != ScreenSpace::independent) {
        // The digit xor that takes the pattern's first point to the target.
        Point2 first = slots_[dimension].pattern.sample(0);
        auto target = first_sample_target(dimension);
        shifts_[dimension] = {target[0] ^ to_fixed(first.x), target[1] ^ to_fixed(first.y)};
      }
    }
    return slots_[dimension].pattern;
  }

  const S& sequence_;
  Pairing pairing_;
  ScreenSpace screen_;
  bool pixel_drawn_, lens_drawn_;
  const StratifiedOrders* orders_ = nullptr;
  const BlueNoiseMask* mask_ = nullptr;
  int x_ = 0, y_ = 0;
  uint64_t domain_ = 0, made_ = 0;
  uint32_t index_ = 0;
  std::array<Slot, cached> slots_;
  std::array<std::array<uint32_t, 2>, cached> shifts_{};
  uint64_t rotations_made_ = 0;
  std::array<Point2, cached> rotations_{};
};

// The radiance of the sample `samples` is at in pixel (x, y): its camera ray, then its path.
template <class Samples>
glm::vec3 sample_radiance(const SceneView& view, const PathSettings& settings, Samples& samples,
                          int width, int height, int x, int y, bool moving, PixelSampling pixel_sampling) {
  Point2 pixel = pixel_sampling == PixelSampling::box ? samples.get(dimensions::pixel) : Point2{0.5f, 0.5f};
  Point2 lens = view.scene.camera.aperture_radius > 0 ? samples.get(dimensions::lens) : Point2{0.5f, 0.5f};
  // Static scenes draw no time: the dimension stays unused and nothing else shifts.
  float time = moving ? samples.get(dimensions::time).x : 0.0f;
  CameraRay ray = camera_ray(view.scene.camera, float(width) / float(height), (float(x) + pixel.x) / float(width),
                             (float(y) + pixel.y) / float(height), lens, time);
  return trace_path(view, ray.origin, ray.direction, samples, settings, time);
}

}  // namespace pmj
