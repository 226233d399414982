// How an image's error against a reference is distributed over the screen: what blue-noise
// error distribution is meant to improve. Computed with OpenImageIO's image algorithms.
#pragma once

#include <OpenImageIO/imagebuf.h>

namespace pmj {

// The width of the Gaussian kernel behind `blurred_rmse`, in pixels (OpenImageIO's
// "gaussian" of this width has a standard deviation of a quarter of it: 1 pixel).
constexpr float error_blur_width = 4.0f;

struct ErrorDistribution {
  double rmse;          // over pixels and channels
  double blurred_rmse;  // the same after blurring the error by the kernel above
  // The error's power at spatial frequencies up to 1/8 cycle per pixel (a quarter of the band
  // to Nyquist), the mean of R, G and B's error, over its mean power at every frequency but
  // 0: white noise gives 1, blue noise less.
  double low_frequency_power;
};

// `image` and `reference`: the same size, with at least the channels R, G, B first.
ErrorDistribution error_distribution(const OIIO::ImageBuf& image, const OIIO::ImageBuf& reference);

}  // namespace pmj
