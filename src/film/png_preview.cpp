#include "film/png_preview.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "film/atomic_file.h"

namespace pmj {

namespace {

void write_png_atomically(const std::string& path, const OIIO::ImageBuf& image, const char* what) {
  write_atomically(path, ".png", [&](const std::string& temporary) {
    if (image.has_error() || !image.write(temporary, OIIO::TypeDesc::UINT8))
      throw std::runtime_error("the " + std::string(what) + ": " + image.geterror());
  });
}

}  // namespace

void write_png_preview(const std::string& path, const Film& film, float exposure_stops) {
  OIIO::ImageBuf linear(OIIO::ImageSpec(film.width, film.height, 3, OIIO::TypeDesc::FLOAT));
  float scale = std::exp2(exposure_stops);
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) {
      glm::dvec3 m = film.at(x, y).mean();
      float rgb[3] = {float(m.x) * scale, float(m.y) * scale, float(m.z) * scale};
      linear.setpixel(x, y, rgb);
    }
  OIIO::ImageBuf srgb = OIIO::ImageBufAlgo::colorconvert(linear, "linear", "sRGB");
  write_png_atomically(path, srgb, "preview");
}

void write_spp_heat_map(const std::string& path, const Film& film) {
  uint32_t lo = UINT32_MAX, hi = 0;
  for (const PixelSums& p : film.pixels) lo = std::min(lo, p.next), hi = std::max(hi, p.next);
  // Inferno's colours at 0, 1/4, ..., 1: dark for few samples, bright for many.
  constexpr float stops[5][3] = {{0.001f, 0.000f, 0.014f}, {0.341f, 0.062f, 0.429f}, {0.735f, 0.216f, 0.330f},
                                 {0.978f, 0.558f, 0.035f}, {0.988f, 0.998f, 0.645f}};
  const double span = std::log2(double(std::max(hi, 1u))) - std::log2(double(std::max(lo, 1u)));
  OIIO::ImageBuf image(OIIO::ImageSpec(film.width, film.height, 3, OIIO::TypeDesc::FLOAT));
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) {
      const double n = std::max(film.at(x, y).next, 1u);
      const double t = span > 0 ? (std::log2(n) - std::log2(double(std::max(lo, 1u)))) / span : 0.0;
      const double f = 4 * std::clamp(t, 0.0, 1.0);
      const int k = std::min(3, int(f));
      float rgb[3];
      for (int c = 0; c < 3; ++c) rgb[c] = float(stops[k][c] + (f - k) * (stops[k + 1][c] - stops[k][c]));
      image.setpixel(x, y, rgb);
    }
  write_png_atomically(path, image, "sample-count map");
}

}  // namespace pmj
