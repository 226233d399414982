// The compare experiment: the image error against a reference per sequence (with its pairing
// and screen-space mode) and sample count, averaged over seeds, with the render time, and
// adaptive renders at given thresholds: the seed's "comparison of sequences".
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "render/adaptive.h"
#include "render/ray_tracer.h"
#include "render/scene_lighting.h"
#include "sampling/sample_layout.h"

namespace pmj {

struct CompareSettings {
  std::string scene, reference;  // the reference's size sets the resolution
  std::vector<std::string> sequences;
  std::vector<uint32_t> spp;  // each reached progressively from the last
  uint32_t seeds = 4;         // seeds 1..seeds
  PixelSampling pixel = PixelSampling::box;
  int max_depth = 5, roulette_depth = 3;
  Intersection intersection = default_intersection;
  std::vector<Pairing> pairings;  // empty: each sequence's default_pairing, unlabelled
  std::vector<ScreenSpace> screen_spaces = {ScreenSpace::independent};
  std::vector<double> adaptive;  // thresholds; a row each, up to the largest count
  uint32_t min_spp = 16;
  std::optional<int> adaptive_pool;  // empty: the rule's default_pool_radius
  AdaptiveRule adaptive_rule = AdaptiveRule::relative;
  LightingOptions lighting;
  bool visible_normals = true;  // --bsdf-sampling vndf (false: cosine; integrator.h's PathSettings)
};

inline constexpr double not_measured = std::numeric_limits<double>::quiet_NaN();

struct CompareRow {
  std::string sequence;  // "NAME[/pairing=P][/screen=S][/[least-squares/]adaptive=T]"
  double spp;            // the renders' mean spp
  double rmse_mean, rmse_std, seconds_mean, samples_per_second, cpu_seconds_mean;
  double blurred_rmse_mean, blurred_rmse_std, low_frequency_power_mean, low_frequency_power_std;  // error_distribution.h
  // Uniform rows over two seeds or more (else NaN): the rate alpha at which the pixels'
  // variance falls (as n^(-2 alpha)), and the RMSE ratio of the best allocation at that rate;
  // over four or more, that ratio with the bias of the seeds' noise taken out. The same
  // with no model, from the pixels' variances measured at every count of the row's sequence.
  double error_rate = not_measured;
  double best_allocation_ratio = not_measured;
  double debiased_allocation_ratio = not_measured;
  double measured_allocation_ratio = not_measured;
  double debiased_measured_allocation_ratio = not_measured;
};

struct CompareResult {
  double reference_rmse;  // the reference's own predicted error (NaN without its variance)
  std::vector<CompareRow> rows;
};

// Checks every sequence against its pairings and screen-space modes before rendering;
// throws std::runtime_error naming the option that does not fit.
CompareResult run_compare(const CompareSettings& settings);

}  // namespace pmj
