// A pixel's samples and the radiance of one of them: what every renderer pass does per
// sample, shared with the benchmarks that take it apart.
#pragma once

#include <array>
#include <cstdint>
#include <new>
#include <type_traits>

#include "camera_rays.h"
#include "integrator.h"

namespace pmj {

// How a sample picks its position in the pixel: drawn from the pixel dimension (the box
// filter's pixel integral), or always the centre, so that only the other dimensions vary
// (the seed's area-light experiments).
enum class PixelSampling { box, centre };

// The patterns of the pixel being rendered, built on first use: a dimension never drawn
// costs nothing. One per tile, reused from pixel to pixel, so that starting a pixel costs
// clearing a mask rather than constructing 64 patterns' worth of storage.
template <class S>
class PixelSamples {
  using Pattern = typename S::Pattern;
  static_assert(std::is_trivially_destructible_v<Pattern>);

 public:
  explicit PixelSamples(const S& sequence) : sequence_(sequence) {}
  void start_pixel(uint64_t domain) { domain_ = domain, made_ = 0; }
  void start(uint32_t index) { index_ = index; }
  Point2 get(uint32_t dimension) {
    if (dimension >= cached) return sequence_.pattern(domain_, dimension).sample(index_);
    return pattern(dimension).sample(index_);
  }
  // The class of the sample by the pattern of `dimension`: the split adaptive sampling
  // relies on.
  int sample_class(uint32_t dimension) { return pattern(dimension).sample_class(index_); }

 private:
  static constexpr uint32_t cached = 64;  // the bits of made_
  union Slot {
    Slot() {}  // left unconstructed until made_ says otherwise
    Pattern pattern;
  };

  const Pattern& pattern(uint32_t dimension) {
    if (!(made_ >> dimension & 1)) {
      new (&slots_[dimension].pattern) Pattern(sequence_.pattern(domain_, dimension));
      made_ |= uint64_t(1) << dimension;
    }
    return slots_[dimension].pattern;
  }

  const S& sequence_;
  uint64_t domain_ = 0, made_ = 0;
  uint32_t index_ = 0;
  std::array<Slot, cached> slots_;
};

// Pixels are domains keyed by their coordinates, so a pixel keeps its samples whatever the
// resolution of the image around it.
inline uint64_t pixel_domain(int x, int y) { return uint64_t(uint32_t(y)) << 32 | uint32_t(x); }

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
