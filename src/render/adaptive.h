// Adaptive sampling from the two classes' independent estimates of every pixel.
//
// A pixel's error is measured as Cycles measures its half buffer: the difference between
// the mean of all samples, I, and the mean of class A alone, summed over the channels and
// divided by 1e-4 plus the square root of the brightness b = I.r + I.g + I.b (with equal
// classes |I - A| is half the class difference). Unlike Cycles, which divides by b itself
// above b = 1, the square root holds at every brightness: where noise grows with
// brightness, stopping at a threshold on error / sqrt(b) spends samples roughly in
// proportion to each pixel's noise, which is what minimises the image's squared error,
// and it keeps sampling the bright edges of lights that dominate it.
//
// The least-squares rule (`AdaptiveRule::least_squares`) aims at the image's squared error
// instead. A pixel's next samples lower its squared error e^2 by about e^2 / n each, so the
// total is least when every pixel stops at the same e / sqrt(n): its error is e / sqrt(n),
// and a threshold T gives n = sigma / T for independent samples of deviation sigma, whatever
// the brightness. Its thresholds are on another scale than the relative rule's.
// The pixel's variance of the mean e^2 is estimated twice: from the classes, (I - A)^2,
// which sees the sequence's stratification but rests on one difference and is often low by
// chance; and from the samples' own variance over n, steady but blind to stratification. The
// rule takes the second, scaled by the ratio of the first to the second summed over the
// window: how much better than independent samples the sequence does varies slowly across
// the screen, the pixel's noise need not. On anchor cornell this lowers the RMSE at equal
// samples by 4-6% against the class difference alone.
//
// Under the relative rule one pixel's difference is a one-sample estimate too, so its
// error is the larger of the pixel's own and its mean over the window: a pixel stops only
// when it and its neighbourhood look converged. Under either rule, pixels whose error is below
// the threshold stop; a pixel next to one that goes on goes on too while it has fewer samples
// than that one (a one-pixel dilation), so that an edge is not frozen on a lucky estimate.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "film/film.h"
#include "render/renderer.h"

namespace pmj {

enum class AdaptiveRule { relative, least_squares };
inline constexpr std::array all_adaptive_rules{AdaptiveRule::relative, AdaptiveRule::least_squares};

std::optional<AdaptiveRule> parse_adaptive_rule(std::string_view name);
std::string_view adaptive_rule_name(AdaptiveRule rule);

// The window each rule pools over unless told: 3x3 for the relative rule, whose thresholds
// were measured with it; 9x9 for the least-squares rule, whose window only sets the
// sequence's gain, which varies slowly across the screen (on anchor cornell 9x9 gives
// 0.01-0.02 less error at equal samples than 3x3, and 17x17 no less than 9x9).
int default_pool_radius(AdaptiveRule rule);

struct AdaptiveSettings {
  double threshold = 0.01;
  uint32_t min_spp = 16;   // every pixel gets these before any stops; a multiple of 4
  uint32_t max_spp = 1024;
  int pool_radius = 1;     // the window is (2r + 1)^2 pixels; 0: the pixel alone
  AdaptiveRule rule = AdaptiveRule::relative;
};

// Per pixel, row-major; +inf where a class is still empty.
std::vector<float> adaptive_errors(const Film& film, int pool_radius, AdaptiveRule rule = AdaptiveRule::relative);

// How many samples each pixel gets next: none once it has converged (and no unconverged
// neighbour has more samples) or reached max_spp; up to min_spp first; then a quarter of what it has,
// rounded down to a power of two, and at least 4, so that the classes stay equal.
std::vector<uint32_t> next_pass_counts(const Film& film, std::span<const float> errors, const AdaptiveSettings& s);

// One adaptive pass: the counts above, rendered. No samples drawn means the render is done.
// `errors` holds the film's errors (empty: not known yet) and is left holding them after the
// pass, so that each pass measures the film once.
PassStats adaptive_pass(const SceneView& view, const Sequence& sequence, const PathSettings& settings, Film& film,
                        const AdaptiveSettings& adaptive, SampleLayout layout, std::vector<float>& errors);

}  // namespace pmj
