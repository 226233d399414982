// Does a rendered image match a reference? Two tests, from variances rather than a
// tolerance picked by hand (see pixel_estimates.h for both kinds):
// - per pixel, a z-test of each channel's difference, Bonferroni-corrected over the three
//   channels and Sidak-corrected over the pixels; the image passes when at least
//   `min_pixel_pass` of its pixels pass (a few may fail where rare paths carry the light,
//   which no sample count makes normal);
// - over the image, its RMSE against the bound the variances predict: the expected squared
//   error plus `sigmas` standard deviations of its estimate.
// The image's variance is predicted from the reference's per-sample variance and the
// image's own sample counts, as for independent samples: exact for the random sequence,
// and an overestimate for stratified ones (whose images should then pass by far). A
// variance estimated from the image itself would have too few samples behind it: a pixel
// whose rare paths were all missed looks exact. The reference adds its own variance.
#pragma once

#include <vector>

#include "film/pixel_estimates.h"

namespace pmj {

struct ComparisonSettings {
  double alpha = 0.01;             // family-wise significance over all pixels
  double min_pixel_pass = 0.9975;  // share of pixels that must pass
  double sigmas = 4;               // width of the RMSE bound
};

struct ImageComparison {
  double pixel_alpha = 0;      // per-pixel significance after the correction
  double pixel_pass = 0;       // share of pixels passing
  double rmse = 0;             // over pixels and channels
  double expected_rmse = 0;    // predicted by the variances
  double rmse_bound = 0;
  double reference_rmse = 0;   // the reference's own predicted error
  std::vector<double> z;       // per pixel: the largest |z| of its channels
  bool passed(const ComparisonSettings& s) const { return pixel_pass >= s.min_pixel_pass && rmse <= rmse_bound; }
};

// Throws std::invalid_argument when the sizes differ or a variance needed is unknown.
ImageComparison compare_images(const PixelEstimates& image, const PixelEstimates& reference,
                               const ComparisonSettings& settings);

// How well the image's own two classes predict its error: the RMSE their variances
// predict over the RMSE measured against the reference (less the reference's own
// predicted error, in quadrature), over the whole image and over each of the `regions` x
// `regions` blocks of it. 1 is a perfect estimate; above 1 the classes overstate the error.
struct ClassCalibration {
  double predicted_rmse = 0, measured_rmse = 0;
  double ratio = 0;                   // predicted over measured, whole image
  std::vector<double> region_ratios;  // row-major blocks
};
ClassCalibration calibrate_classes(const PixelEstimates& image, const PixelEstimates& reference, int regions);

}  // namespace pmj
