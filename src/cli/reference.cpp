// `pmjtrace reference` turns a long render into a small reference image; `pmjtrace check`
// decides whether a render matches one (image_comparison.h), writing the evidence when not.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "analysis/image_comparison.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "film/exr_file.h"

namespace pmj {

namespace {

struct ReferenceOptions {
  std::string render, output;
};

void make_reference(const ReferenceOptions& o) {
  RenderFile render = read_exr_state(o.render);
  PixelEstimates image = pixel_estimates(render.film);
  for (const auto& v : image.variance)
    if (std::isinf(v.x)) throw std::runtime_error(o.render + ": a pixel has a class without samples (render at least 4 spp)");
  write_reference_exr(o.output, image, render.metadata);
  double sum = 0;
  for (const auto& v : image.variance) sum += v.x + v.y + v.z;
  std::printf("predicted RMSE of %s: %.6g (from its two classes)\n", o.output.c_str(),
              std::sqrt(sum / (3.0 * double(image.variance.size()))));
}

struct CheckOptions {
  std::string image, reference, failure_dir;
  ComparisonSettings settings;
};

// The image, the reference and their difference with its z map, named after the image.
void write_failure_images(const CheckOptions& o, const PixelEstimates& image, const PixelEstimates& reference,
                          const ImageComparison& comparison) {
  std::filesystem::create_directories(o.failure_dir);
  const std::string stem = (std::filesystem::path(o.failure_dir) / std::filesystem::path(o.image).stem()).string();
  const size_t n = image.mean.size();
  auto rgb = [&](const PixelEstimates& e) {
    std::vector<std::vector<float>> planes(3, std::vector<float>(n));
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) planes[c][i] = float(e.mean[i][c]);
    return planes;
  };
  write_float_exr(stem + ".image.exr", image.width, image.height, {"R", "G", "B"}, rgb(image));
  write_float_exr(stem + ".reference.exr", image.width, image.height, {"R", "G", "B"}, rgb(reference));
  std::vector<std::vector<float>> error(4, std::vector<float>(n));
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) error[c][i] = float(image.mean[i][c] - reference.mean[i][c]);
    error[3][i] = float(comparison.z[i]);
  }
  write_float_exr(stem + ".error.exr", image.width, image.height, {"R", "G", "B", "Z"}, error);
  std::printf("wrote %s.{image,reference,error}.exr (error: R, G, B differences and Z, the pixel's deviate)\n",
              stem.c_str());
}

void check(const CheckOptions& o) {
  PixelEstimates image = read_pixel_estimates(o.image);
  PixelEstimates reference = read_pixel_estimates(o.reference);
  ImageComparison c;
  try {
    c = compare_images(image, reference, o.settings);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(o.image + " against " + o.reference + ": " + e.what());
  }
  const bool pixels_ok = c.pixel_pass >= o.settings.min_pixel_pass, rmse_ok = c.rmse <= c.rmse_bound;
  std::printf("pixels passing: %.4f%% (need %.2f%%; per-pixel significance %.3g)\n", 100 * c.pixel_pass,
              100 * o.settings.min_pixel_pass, c.pixel_alpha);
  std::printf("RMSE: %.6g (expected %.6g, bound %.6g; the reference's own %.3g)\n", c.rmse, c.expected_rmse,
              c.rmse_bound, c.reference_rmse);
  if (!std::isinf(image.variance.front().x)) {
    ClassCalibration k = calibrate_classes(image, reference, 4);
    auto [lo, hi] = std::minmax_element(k.region_ratios.begin(), k.region_ratios.end());
    std::printf("class estimate: predicted RMSE %.6g, measured %.6g (less the reference's), ratio %.3f; "
                "over 4x4 regions %.3f to %.3f\n", k.predicted_rmse, k.measured_rmse, k.ratio, *lo, *hi);
  }
  if (pixels_ok && rmse_ok) {
    std::printf("PASS\n");
    return;
  }
  std::printf("FAIL:%s%s\n", pixels_ok ? "" : " too few pixels pass", rmse_ok ? "" : " RMSE over its bound");
  if (!o.failure_dir.empty()) write_failure_images(o, image, reference, c);
  throw ExitStatus{1};
}

}  // namespace

void add_reference_commands(CLI::App& app) {
  auto r = std::make_shared<ReferenceOptions>();
  auto* ref = app.add_subcommand("reference", "Write a render's pixel means and their variances as a small reference EXR");
  ref->add_option("render", r->render, "EXR written by pmjtrace render")->required()->check(CLI::ExistingFile);
  ref->add_option("-o,--output", r->output, "Reference EXR: half-float R, G, B; float variance.R/G/B, sample_variance.R/G/B; spp")->required();
  ref->callback([r] { make_reference(*r); });

  auto o = std::make_shared<CheckOptions>();
  auto* cmd = app.add_subcommand("check", "Test a render against a reference: per-pixel chi-square and an RMSE bound, "
                                          "from the variances of both; exits 1 when they differ");
  cmd->add_option("image", o->image, "EXR written by pmjtrace render")->required()->check(CLI::ExistingFile);
  cmd->add_option("--reference", o->reference, "Reference EXR (from pmjtrace reference, or a render)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--alpha", o->settings.alpha, "Family-wise significance over the pixels")
      ->check(finite_range(1e-12, 0.5))
      ->capture_default_str();
  cmd->add_option("--min-pixel-pass", o->settings.min_pixel_pass, "Share of pixels that must pass")
      ->check(finite_range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--failure-dir", o->failure_dir, "On failure, write the image, the reference and the error here");
  cmd->callback([o] { check(*o); });
}

}  // namespace pmj
