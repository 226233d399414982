// Per-pixel accumulation of the box-filtered pixel integral: sums in double with integer
// sample counts for each of the two classes, and the sum of squares of all samples.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace pmj {

struct PixelSums {
  glm::dvec3 sum[2]{};     // per class
  uint32_t count[2]{};     // per class
  glm::dvec3 sum_squares{};
  uint32_t next = 0;  // the index of the pixel's next sample (a non-finite one is skipped)
  void add(int c, glm::dvec3 value) {
    sum[c] += value;
    ++count[c];
    sum_squares += value * value;
  }
  uint32_t samples() const { return count[0] + count[1]; }
  glm::dvec3 mean() const {
    uint32_t n = samples();
    return n ? (sum[0] + sum[1]) / double(n) : glm::dvec3(0.0);
  }
  glm::dvec3 class_mean(int c) const { return count[c] ? sum[c] / double(count[c]) : glm::dvec3(0.0); }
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
