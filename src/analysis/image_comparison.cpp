#include "analysis/image_comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace pmj {

ImageComparison compare_images(const PixelEstimates& image, const PixelEstimates& reference,
                               const ComparisonSettings& settings) {
  if (image.width != reference.width || image.height != reference.height)
    throw std::invalid_argument("the image is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                " but the reference is " + std::to_string(reference.width) + "x" +
                                std::to_string(reference.height));
  const size_t n = image.mean.size();
  for (size_t i = 0; i < n; ++i) {
    const char* problem = image.samples[i] == 0                  ? "the image has no samples"
                          : std::isinf(reference.variance[i].x)        ? "the reference has a class without samples"
                          : std::isinf(reference.sample_variance[i].x) ? "the reference has fewer than 2 samples"
                                                                       : nullptr;
    if (problem)
      throw std::invalid_argument("pixel (" + std::to_string(i % image.width) + ", " + std::to_string(i / image.width) +
                                  "): " + problem);
  }

  ImageComparison result;
  result.pixel_alpha = -std::expm1(std::log1p(-settings.alpha) / double(n));
  result.z.resize(n);
  size_t passing = 0;
  double squared_error = 0, expected = 0, reference_expected = 0, spread = 0;
  for (size_t i = 0; i < n; ++i) {
    double z_max = 0, term = 0;
    bool impossible = false;  // a difference where both claim to be exact
    for (int c = 0; c < 3; ++c) {
      const double d = image.mean[i][c] - reference.mean[i][c];
      const double v = reference.sample_variance[i][c] / image.samples[i] + reference.variance[i][c];
      squared_error += d * d;
      expected += v;
      reference_expected += reference.variance[i][c];
      term += d * d - v;
      if (v > 0) {
        z_max = std::max(z_max, std::abs(d) / std::sqrt(v));
      } else if (d != 0) {
        impossible = true;
      }
    }
    spread += term * term;
    // Bonferroni over the channels: they are strongly correlated (a white light moves all
    // three together), which a chi-square over them would take for independent evidence.
    double tail = impossible ? 0.0 : std::min(1.0, 3 * std::erfc(z_max / std::numbers::sqrt2));
    if (tail >= result.pixel_alpha) ++passing;
    result.z[i] = impossible ? std::numeric_limits<double>::infinity() : z_max;
  }
  const double values = 3.0 * double(n);
  result.pixel_pass = double(passing) / double(n);
  result.rmse = std::sqrt(squared_error / values);
  result.expected_rmse = std::sqrt(expected / values);
  result.reference_rmse = std::sqrt(reference_expected / values);
  // The per-pixel terms d^2 - v have mean zero for a matching image; their spread is
  // measured rather than assumed, so heavy-tailed pixels widen the bound honestly.
  result.rmse_bound = std::sqrt(std::max(0.0, (expected + settings.sigmas * std::sqrt(spread)) / values));
  return result;
}

ClassCalibration calibrate_classes(const PixelEstimates& image, const PixelEstimates& reference, int regions) {
  if (image.width != reference.width || image.height != reference.height)
    throw std::invalid_argument("calibrate_classes: the images differ in size");
  struct Sums {
    double predicted = 0, squared_error = 0, reference = 0;
    double ratio(double* predicted_rmse = nullptr, double* measured_rmse = nullptr) const {
      const double measured = std::sqrt(std::max(0.0, squared_error - this->reference));
      if (predicted_rmse) *predicted_rmse = std::sqrt(predicted);
      if (measured_rmse) *measured_rmse = measured;
      return std::sqrt(predicted) / measured;
    }
  };
  Sums all;
  std::vector<Sums> blocks(size_t(regions) * regions);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const size_t i = size_t(y) * image.width + x;
      Sums& block = blocks[size_t(y * regions / image.height) * regions + size_t(x * regions / image.width)];
      for (int c = 0; c < 3; ++c) {
        const double d = image.mean[i][c] - reference.mean[i][c];
        for (Sums* s : {&all, &block}) {
          s->predicted += image.variance[i][c];
          s->squared_error += d * d;
          s->reference += reference.variance[i][c];
        }
      }
    }
  ClassCalibration c;
  const double values = 3.0 * double(image.mean.size());
  for (double* v : {&all.predicted, &all.squared_error, &all.reference}) *v /= values;
  c.ratio = all.ratio(&c.predicted_rmse, &c.measured_rmse);
  for (const Sums& b : blocks) c.region_ratios.push_back(b.ratio());  // a ratio of sums: no need to normalise
  return c;
}

}  // namespace pmj
