#include "analysis/error_distribution.h"

#include <cmath>
#include <stdexcept>

#include <OpenImageIO/imagebufalgo.h>

namespace pmj {

namespace {

double rms_over_channels(const OIIO::ImageBuf& image) {
  OIIO::ImageBufAlgo::PixelStats stats = OIIO::ImageBufAlgo::computePixelStats(image);
  if (stats.sum2.empty()) throw std::runtime_error("error_distribution: " + image.geterror());
  double sum = 0, count = 0;
  for (size_t c = 0; c < stats.sum2.size(); ++c) sum += stats.sum2[c], count += double(stats.finitecount[c]);
  return std::sqrt(sum / count);
}

}  // namespace

ErrorDistribution error_distribution(const OIIO::ImageBuf& image, const OIIO::ImageBuf& reference) {
  namespace iba = OIIO::ImageBufAlgo;
  OIIO::ROI rgb = image.roi();
  rgb.chbegin = 0, rgb.chend = 3;
  OIIO::ImageBuf error = iba::sub(image, reference, rgb);
  if (error.has_error()) throw std::runtime_error("error_distribution: " + error.geterror());

  ErrorDistribution d{};
  d.rmse = rms_over_channels(error);
  d.blurred_rmse = rms_over_channels(iba::convolve(error, iba::make_kernel("gaussian", error_blur_width, error_blur_width)));

  const float third[3] = {1.0f / 3, 1.0f / 3, 1.0f / 3};
  OIIO::ImageBuf spectrum = iba::fft(iba::channel_sum(error, third));
  if (spectrum.has_error()) throw std::runtime_error("error_distribution: " + spectrum.geterror());
  const int w = spectrum.spec().width, h = spectrum.spec().height;
  double all = 0, low = 0;
  long all_count = 0, low_count = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x == 0 && y == 0) continue;  // the mean error
      // Frequencies in cycles per pixel; the transform is not shifted, so the upper half of
      // each axis holds the negative ones.
      double fx = double(x < (w + 1) / 2 ? x : x - w) / w, fy = double(y < (h + 1) / 2 ? y : y - h) / h;
      float re_im[2];
      spectrum.getpixel(x, y, re_im, 2);
      double power = double(re_im[0]) * re_im[0] + double(re_im[1]) * re_im[1];
      all += power, ++all_count;
      if (std::hypot(fx, fy) <= 0.125) low += power, ++low_count;
    }
  d.low_frequency_power = (low / double(low_count)) / (all / double(all_count));
  return d;
}

}  // namespace pmj
