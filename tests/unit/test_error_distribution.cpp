// The screen-space error measures on images whose spectra are known: white noise, noise
// blurred (low-pass) and noise differenced (high-pass).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <OpenImageIO/imagebufalgo.h>

#include "analysis/error_distribution.h"

namespace pmj {
namespace {

constexpr int side = 256;

// Independent normal noise of standard deviation sigma in R, G, B (the same in all three, so
// that the channels' mean keeps the spectrum), filtered along x: value = sum_k w[k] n[x - k].
OIIO::ImageBuf noise(double sigma, const std::vector<double>& filter, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<double> white(size_t(side) * side);
  for (double& v : white) v = normal(rng);
  OIIO::ImageBuf image(OIIO::ImageSpec(side, side, 3, OIIO::TypeDesc::FLOAT));
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      double v = 0;
      for (size_t k = 0; k < filter.size(); ++k) v += filter[k] * white[size_t(y * side + (x - int(k) + side) % side)];
      float rgb[3] = {float(v), float(v), float(v)};
      image.setpixel(x, y, rgb);
    }
  return image;
}

OIIO::ImageBuf zero() {
  OIIO::ImageBuf image(OIIO::ImageSpec(side, side, 3, OIIO::TypeDesc::FLOAT));
  OIIO::ImageBufAlgo::zero(image);
  return image;
}

// White noise: power 1 at low frequencies. Its band holds about 3200 of the 65535 nonzero
// frequencies, each power exponentially distributed, so the ratio's standard error is about
// 1/sqrt(3200) = 0.018; four of them is the tolerance.
TEST(ErrorDistribution, WhiteNoiseHasUnitLowFrequencyPower) {
  ErrorDistribution d = error_distribution(noise(0.1, {1.0}, 1), zero());
  EXPECT_NEAR(d.rmse, 0.1, 4 * 0.1 / std::sqrt(2.0 * side * side));
  EXPECT_NEAR(d.low_frequency_power, 1.0, 4 * 0.018);
}

// Blurring white noise by the kernel keeps sigma * sqrt(sum of its squared weights), less a
// little at the image's border, where the convolution sees black.
TEST(ErrorDistribution, BlurredRmseOfWhiteNoiseFollowsTheKernel) {
  OIIO::ImageBuf kernel = OIIO::ImageBufAlgo::make_kernel("gaussian", error_blur_width, error_blur_width);
  double sum = 0, squares = 0;
  for (OIIO::ImageBuf::ConstIterator<float> it(kernel); !it.done(); ++it) sum += it[0], squares += it[0] * it[0];
  ASSERT_NEAR(sum, 1.0, 1e-5);
  ErrorDistribution d = error_distribution(noise(0.1, {1.0}, 2), zero());
  EXPECT_NEAR(d.blurred_rmse, 0.1 * std::sqrt(squares), 0.05 * 0.1 * std::sqrt(squares));
}

// Low-pass noise (a running sum of two) has power 2 + 2 cos(2 pi f) along x: above 1 at low
// frequencies; high-pass noise (a difference) has 2 - 2 cos: near 0 there.
TEST(ErrorDistribution, LowAndHighPassNoiseAreTold) {
  double low_pass = error_distribution(noise(0.1, {1.0, 1.0}, 3), zero()).low_frequency_power;
  double high_pass = error_distribution(noise(0.1, {1.0, -1.0}, 4), zero()).low_frequency_power;
  EXPECT_GT(low_pass, 1.5);
  EXPECT_LT(high_pass, 0.5);
}

}  // namespace
}  // namespace pmj
