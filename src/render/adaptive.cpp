#include "render/adaptive.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace pmj {

namespace {

bool classes_filled(const PixelSums& p) { return p.count[0] > 0 && p.count[1] > 0; }

// Cycles' measure: |I - A| summed over the channels, over the square root of the brightness.
float relative_error(const PixelSums& p) {
  const glm::dvec3 all = p.mean(), a = p.class_mean(0);
  const double difference = std::abs(all.x - a.x) + std::abs(all.y - a.y) + std::abs(all.z - a.z);
  return float(difference / (1e-4 + std::sqrt(std::max(0.0, all.x + all.y + all.z))));
}

// Two estimates of the variance of a pixel's mean, summed over the channels: from the
// classes, (I - A)^2, which sees the sequence's stratification but rests on one difference;
// and from the sample variance over n, which has n - 1 degrees of freedom but is what
// independent samples would give.
struct MeanVariance {
  double classes = 0, independent = 0;
  MeanVariance& operator+=(const MeanVariance& o) {
    classes += o.classes, independent += o.independent;
    return *this;
  }
};

MeanVariance mean_variance(const PixelSums& p) {
  const double n = p.samples();
  const glm::dvec3 mean = p.mean(), d = mean - p.class_mean(0);
  const glm::dvec3 spread = glm::max(glm::dvec3(0.0), (p.squares() / n - mean * mean) * (n / (n - 1)));
  return {glm::dot(d, d), (spread.x + spread.y + spread.z) / n};
}

// Rows [0, height) of the film, in parallel.
template <class Row>
void for_rows(const Film& film, Row row) {
  tbb::parallel_for(tbb::blocked_range<int>(0, film.height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) row(y);
  });
}

constexpr float unknown_error = std::numeric_limits<float>::infinity();

// Per pixel, the sum of `values` over its window of (2r + 1)^2 pixels clipped to the image,
// and how many pixels that is: summed along the rows, then along the columns, 2(2r + 1)
// additions a pixel rather than (2r + 1)^2. Direct sums rather than running ones, which
// would subtract: an infinite value (an unknown error) stays infinite, and a sum of
// non-negative values cannot come out negative.
template <class T>
std::pair<std::vector<T>, std::vector<int>> window_sums(const Film& film, const std::vector<T>& values, int r) {
  const int w = film.width, h = film.height;
  std::vector<T> rows(values.size());
  for_rows(film, [&](int y) {
    for (int x = 0; x < w; ++x) {
      T sum{};
      for (int col = std::max(0, x - r); col <= std::min(w - 1, x + r); ++col) sum += values[size_t(y) * w + col];
      rows[size_t(y) * w + x] = sum;
    }
  });
  std::vector<T> sums(values.size());
  std::vector<int> counts(values.size());
  for_rows(film, [&](int y) {
    const int top = std::max(0, y - r), bottom = std::min(h - 1, y + r);
    for (int x = 0; x < w; ++x) {
      T sum{};
      for (int row = top; row <= bottom; ++row) sum += rows[size_t(row) * w + x];
      const size_t i = size_t(y) * w + x;
      sums[i] = sum;
      counts[i] = (bottom - top + 1) * (std::min(w - 1, x + r) - std::max(0, x - r) + 1);
    }
  });
  return {std::move(sums), std::move(counts)};
}

// The relative rule: the larger of a pixel's own error and its window's mean.
std::vector<float> relative_errors(const Film& film, int r) {
  const int w = film.width;
  std::vector<float> own(film.pixels.size());
  for_rows(film, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const PixelSums& p = film.at(x, y);
      own[size_t(y) * w + x] = classes_filled(p) ? relative_error(p) : unknown_error;
    }
  });
  if (r == 0) return own;
  const auto [sums, counts] = window_sums(film, std::vector<double>(own.begin(), own.end()), r);
  std::vector<float> errors(own.size());
  for (size_t i = 0; i < errors.size(); ++i) errors[i] = std::max(own[i], float(sums[i] / counts[i]));
  return errors;
}

// The least-squares rule: the deviation of the mean over the square root of the count, the
// variance of the mean being the independent estimate scaled by the ratio of the two
// estimates over the window (the sequence's gain over independent samples varies slowly
// across the screen, the pixel's own noise level need not).
std::vector<float> least_squares_errors(const Film& film, int r) {
  const int w = film.width;
  std::vector<MeanVariance> variances(film.pixels.size());
  for_rows(film, [&](int y) {
    for (int x = 0; x < w; ++x)
      if (classes_filled(film.at(x, y))) variances[size_t(y) * w + x] = mean_variance(film.at(x, y));
  });
  const auto [window, unused] = window_sums(film, variances, r);
  std::vector<float> errors(film.pixels.size());
  for (size_t i = 0; i < errors.size(); ++i) {
    const PixelSums& p = film.pixels[i];
    if (!classes_filled(p)) {
      errors[i] = unknown_error;
      continue;
    }
    const double gain = window[i].independent > 0 ? window[i].classes / window[i].independent : 0.0;
    errors[i] = float(std::sqrt(gain * variances[i].independent / p.samples()));
  }
  return errors;
}

}  // namespace

std::optional<AdaptiveRule> parse_adaptive_rule(std::string_view name) {
  for (AdaptiveRule r : all_adaptive_rules)
    if (adaptive_rule_name(r) == name) return r;
  return std::nullopt;
}

int default_pool_radius(AdaptiveRule rule) { return rule == AdaptiveRule::least_squares ? 4 : 1; }

std::string_view adaptive_rule_name(AdaptiveRule rule) {
  switch (rule) {
    case AdaptiveRule::relative: return "relative";
    case AdaptiveRule::least_squares: return "least-squares";
  }
  return {};
}

std::vector<float> adaptive_errors(const Film& film, int pool_radius, AdaptiveRule rule) {
  return rule == AdaptiveRule::least_squares ? least_squares_errors(film, pool_radius)
                                             : relative_errors(film, pool_radius);
}

std::vector<uint32_t> next_pass_counts(const Film& film, std::span<const float> errors, const AdaptiveSettings& s) {
  const int w = film.width, h = film.height;
  std::vector<uint8_t> unconverged(film.pixels.size());
  // A pixel at the maximum counts as converged: it cannot take more, nor keep others going.
  for (size_t i = 0; i < unconverged.size(); ++i) {
    const uint32_t n = film.pixels[i].next;
    unconverged[i] = n < s.min_spp || (!(errors[i] < s.threshold) && n < s.max_spp);
  }
  std::vector<uint32_t> counts(film.pixels.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      const uint32_t n = film.pixels[i].next;
      // The one-pixel dilation: a pixel next to an unconverged one goes on while it has fewer
      // samples than that neighbour. Its estimate then rests on as many samples as the
      // neighbour's, which is what keeps an edge from freezing on a lucky one; beyond that
      // the dilation would only spend samples where the pixel's own estimate says none are due.
      bool active = unconverged[i];
      for (int v = std::max(0, y - 1); v <= std::min(h - 1, y + 1) && !active; ++v)
        for (int u = std::max(0, x - 1); u <= std::min(w - 1, x + 1) && !active; ++u) {
          const size_t j = size_t(v) * w + u;
          active = unconverged[j] && film.pixels[j].next > n;
        }
      if (!active || n >= s.max_spp) continue;
      // A power of two: the pixel's samples stay whole blocks of its sequence, which a
      // progressive sequence stratifies best (at anchor cornell's 50-160 spp, 1-2% less error
      // than steps of exactly a quarter).
      const uint32_t step = n < s.min_spp ? s.min_spp - n : std::bit_floor(std::max(4u, n / 4));
      counts[i] = std::min(step, s.max_spp - n);
    }
  return counts;
}

PassStats adaptive_pass(const SceneView& view, const Sequence& sequence, const PathSettings& settings, Film& film,
                        const AdaptiveSettings& adaptive, SampleLayout layout, std::vector<float>& errors) {
  if (errors.empty()) errors = adaptive_errors(film, adaptive.pool_radius, adaptive.rule);
  std::vector<uint32_t> counts = next_pass_counts(film, errors, adaptive);
  PassStats stats = render_pass(view, sequence, settings, film, counts, layout);
  if (stats.samples > 0) errors = adaptive_errors(film, adaptive.pool_radius, adaptive.rule);
  return stats;
}

}  // namespace pmj
