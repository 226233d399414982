// Per-pixel accumulation of the box-filtered pixel integral: exact sums (film/exact_sum.h)
// with integer sample counts for each of the two classes, and the sum of squares of all
// samples. Exact, so that a pixel's sums are the same however its samples were split
// between renders and merged.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "film/exact_sum.h"

namespace pmj {

struct PixelSums {
  // Sums of samples below 2^31 over up to 2^32 samples stay below 2^63; their resolution of
  // 2^-62 holds every float from 2^-39 up exactly. Squares (up to 2^62 each) need 95 integer
  // bits, which leave a resolution of 2^-32.
  static constexpr int sum_fraction_bits = 62, square_fraction_bits = 32;

  ExactRgb<sum_fraction_bits> sum[2];  // per class
  ExactRgb<square_fraction_bits> sum_squares;
  uint32_t count[2]{};  // per class
  uint32_t next = 0;    // the index of the pixel's next sample (a dropped one is skipped)

  // Whether a sample can be accumulated: finite, and small enough for the sums' range.
  static bool accepts(glm::vec3 v) {
    for (int c = 0; c < 3; ++c)
      if (!(std::abs(v[c]) < max_sample_magnitude)) return false;
    return true;
  }
  void add(int c, glm::vec3 value) {
    sum[c].add(value);
    ++count[c];
    sum_squares.add_squares(value);
  }
  // Another render's samples of this pixel (`next` is the caller's to set).
  void merge(const PixelSums& o) {
    for (int c = 0; c < 2; ++c) sum[c] += o.sum[c], count[c] += o.count[c];
    sum_squares += o.sum_squares;
  }
  uint32_t samples() const { return count[0] + count[1]; }
  glm::dvec3 total() const { return sum[0].value() + sum[1].value(); }
  glm::dvec3 squares() const { return sum_squares.value(); }
  glm::dvec3 mean() const {
    const uint32_t n = samples();
    if (n == 0) return glm::dvec3(0.0);
    ExactRgb<sum_fraction_bits> all = sum[0];
    all += sum[1];
    return all.value() / double(n);
  }
  glm::dvec3 class_mean(int c) const { return count[c] ? sum[c].value() / double(count[c]) : glm::dvec3(0.0); }
  bool operator==(const PixelSums&) const = default;
};

struct Film {
  int width = 0, height = 0;
  std::vector<PixelSums> pixels;
  Film(int w, int h) : width(w), height(h), pixels(size_t(w) * h) {}
  PixelSums& at(int x, int y) { return pixels[size_t(y) * width + x]; }
  const PixelSums& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
  uint64_t samples() const {
    uint64_t n = 0;
    for (const PixelSums& p : pixels) n += p.samples();
    return n;
  }
};

}  // namespace pmj
