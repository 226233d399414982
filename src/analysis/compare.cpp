#include "analysis/compare.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numeric>
#include <stdexcept>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "analysis/allocation_bound.h"
#include "analysis/error_distribution.h"
#include "film/exr_file.h"
#include "render/gltf_scene.h"
#include "render/image_decoding.h"
#include "render/renderer.h"
#include "sampling/sequence_traits.h"

namespace pmj {

namespace {

// Seconds of CPU time used by all of the process's threads.
double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The reference's own predicted error, from its variance layer: it adds in quadrature to
// every RMSE measured against it. NaN for a reference without one (made elsewhere).
double reference_rmse(const std::string& path, const OIIO::ImageSpec& spec) {
  if (spec.channelindex("variance.R") < 0 && spec.channelindex("state.A.count") < 0) return not_measured;
  PixelEstimates reference = read_pixel_estimates(path);
  double sum = 0;
  for (const auto& v : reference.variance) sum += v.x + v.y + v.z;
  return std::sqrt(sum / (3.0 * double(reference.variance.size())));
}

// The reference's R, G, B channels, looked up by name (OpenEXR and OpenImageIO list them in
// different orders).
OIIO::ImageBuf read_reference(const std::string& path, double& own_rmse) {
  OIIO::ImageBuf file(path);
  if (!file.read()) throw std::runtime_error(path + ": cannot read the reference: " + file.geterror());
  int channels[3];
  const char* names[3] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c) {
    channels[c] = file.spec().channelindex(names[c]);
    if (channels[c] < 0) throw std::runtime_error(path + ": the reference has no channel " + names[c]);
  }
  own_rmse = reference_rmse(path, file.spec());
  return OIIO::ImageBufAlgo::channels(file, 3, channels);
}

OIIO::ImageBuf film_image(const Film& film) {
  OIIO::ImageBuf image(OIIO::ImageSpec(film.width, film.height, 3, OIIO::TypeDesc::FLOAT));
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) {
      glm::dvec3 m = film.at(x, y).mean();
      float rgb[3] = {float(m.x), float(m.y), float(m.z)};
      image.setpixel(x, y, rgb);
    }
  return image;
}

// The rate at which the total variance falls from count a to count b: alpha in n^(-2 alpha).
// Where noise makes it rise, the rate of independent samples, 1/2.
double variance_rate(double variance_a, double variance_b, double a, double b) {
  const double alpha = -0.5 * std::log(variance_b / variance_a) / std::log(b / a);
  return std::isfinite(alpha) && alpha > 0 ? alpha : 0.5;
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

double standard_deviation(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double sum = 0;
  for (double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / double(v.size() - 1));
}

// What the renders of one row measured, one entry per seed.
struct Measurements {
  std::vector<double> rmse, seconds, cpu, blurred, low_power, samples;
  void add(const ErrorDistribution& e, double elapsed, double elapsed_cpu) {
    rmse.push_back(e.rmse), blurred.push_back(e.blurred_rmse), low_power.push_back(e.low_frequency_power);
    seconds.push_back(elapsed), cpu.push_back(elapsed_cpu);
  }
  CompareRow row(std::string label, double spp, double samples_per_second) const {
    return {std::move(label), spp, mean(rmse), standard_deviation(rmse), mean(seconds), samples_per_second,
            mean(cpu), mean(blurred), standard_deviation(blurred), mean(low_power), standard_deviation(low_power)};
  }
};

// A sequence with one pairing and one screen-space mode.
struct Variant {
  std::string name, label;
  SampleLayout layout;
};

// Every sequence with every pairing and screen-space mode, checked before anything is
// rendered. The default pairing, and a lone default screen-space mode, leave the label alone.
std::vector<Variant> variants(const CompareSettings& o) {
  std::vector<Variant> result;
  const bool label_pairing = !o.pairings.empty();
  const std::vector<std::optional<Pairing>> pairings =
      label_pairing ? std::vector<std::optional<Pairing>>(o.pairings.begin(), o.pairings.end())
                    : std::vector<std::optional<Pairing>>{std::nullopt};
  const bool label_screen = o.screen_spaces != std::vector<ScreenSpace>{ScreenSpace::independent};
  for (const auto& name : o.sequences)
    for (const auto& given : pairings)
      for (ScreenSpace screen : o.screen_spaces) {
        const Sequence sequence = make_sequence(name, 1);
        const Pairing pairing = given.value_or(default_pairing(sequence));
        if (!supports_pairing(sequence, pairing))
          throw std::runtime_error("--pairings: " + name + " cannot be paired '" + std::string(pairing_name(pairing)) + "'");
        if (!supports_screen_space(sequence, screen))
          throw std::runtime_error("--screen-spaces: " + name + " loses its strata under '" +
                                   std::string(screen_space_name(screen)) + "'");
        std::string label = name;
        if (label_pairing) label += "/pairing=" + std::string(pairing_name(pairing));
        if (label_screen) label += "/screen=" + std::string(screen_space_name(screen));
        result.push_back({name, label, {o.pixel, pairing, screen}});
      }
  return result;
}

class Experiment {
 public:
  explicit Experiment(const CompareSettings& o)
      : o_(o), spp_(o.spp), reference_(read_reference(o.reference, reference_rmse_)),
        width_(reference_.spec().width), height_(reference_.spec().height), scene_(load(o.scene, o.lighting)),
        tracer_(scene_, o.intersection), lights_(scene_), view_{scene_, tracer_, lights_},
        path_{o.max_depth, o.roulette_depth, LightStrategy::mis, o.visible_normals} {
    std::sort(spp_.begin(), spp_.end());
    spp_.erase(std::unique(spp_.begin(), spp_.end()), spp_.end());
    if (spp_.empty()) throw std::runtime_error("--spp: no sample count given");
  }

  double reference_rmse() const { return reference_rmse_; }

  // A row per count, each render continuing the last, with the allocation bounds where the
  // seeds allow them.
  void uniform_rows(const Variant& v, std::vector<CompareRow>& rows) const {
    std::vector<Measurements> at(spp_.size());
    const size_t pixels = size_t(width_) * height_;
    // spread[k][parity]: over the even and the odd seeds. 96 bytes per pixel and count, so
    // only where there is a spread to measure.
    std::vector<std::array<SeedSpread, 2>> spread(o_.seeds >= 2 ? spp_.size() : 0,
                                                  {SeedSpread(pixels), SeedSpread(pixels)});
    for (uint32_t s = 0; s < o_.seeds; ++s) {
      const Sequence sequence = make_sequence(v.name, s + 1);
      Film film(width_, height_);
      double elapsed = 0, elapsed_cpu = 0;
      uint32_t done = 0;
      for (size_t k = 0; k < spp_.size(); ++k) {
        const auto start = std::chrono::steady_clock::now();
        const double start_cpu = cpu_seconds();
        render_pass(view_, sequence, path_, film, spp_[k] - done, v.layout);
        elapsed += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        elapsed_cpu += cpu_seconds() - start_cpu;
        done = spp_[k];
        if (!spread.empty()) spread[k][s % 2].add(film);
        at[k].add(error_distribution(film_image(film), reference_), elapsed, elapsed_cpu);
      }
    }
    const size_t first_row = rows.size();
    for (size_t k = 0; k < spp_.size(); ++k)
      rows.push_back(at[k].row(v.label, spp_[k], double(spp_[k]) * double(pixels) / mean(at[k].seconds)));
    if (!spread.empty()) add_allocation_bounds(spread, std::span(rows).subspan(first_row));
  }

  // A row per threshold, each render from scratch up to the largest count.
  void adaptive_rows(const Variant& v, std::vector<CompareRow>& rows) const {
    const AdaptiveRule rule = o_.adaptive_rule;
    for (double threshold : o_.adaptive) {
      const AdaptiveSettings adaptive{threshold, o_.min_spp, spp_.back(),
                                      o_.adaptive_pool.value_or(default_pool_radius(rule)), rule};
      Measurements m;
      for (uint32_t s = 0; s < o_.seeds; ++s) {
        const Sequence sequence = make_sequence(v.name, s + 1);
        Film film(width_, height_);
        const auto start = std::chrono::steady_clock::now();
        const double start_cpu = cpu_seconds();
        std::vector<float> pixel_errors;
        while (adaptive_pass(view_, sequence, path_, film, adaptive, v.layout, pixel_errors).samples > 0) {}
        m.add(error_distribution(film_image(film), reference_),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              cpu_seconds() - start_cpu);
        m.samples.push_back(double(film.samples()));
      }
      char suffix[64];
      std::snprintf(suffix, sizeof suffix, "%s/adaptive=%g", rule == AdaptiveRule::relative ? "" : "/least-squares",
                    threshold);
      rows.push_back(m.row(v.label + suffix, mean(m.samples) / (double(width_) * height_),
                           mean(m.samples) / mean(m.seconds)));
    }
  }

 private:
  static Scene load(const std::string& path, const LightingOptions& lighting) {
    SceneLoadOptions load_options;
    load_options.decode_image = decode_image_with_oiio;
    std::vector<std::string> warnings;
    Scene scene = load_gltf_scene(path, load_options, warnings);
    light_scene(scene, lighting, warnings);
    for (const auto& w : warnings) std::fprintf(stderr, "pmjtrace: warning: %s\n", w.c_str());
    return scene;
  }

  // The rows' error rates and allocation bounds, from the pixels' spread over the seeds.
  void add_allocation_bounds(const std::vector<std::array<SeedSpread, 2>>& spread, std::span<CompareRow> rows) const {
    // Per count: over all seeds, and over the even and the odd ones where each has two.
    std::vector<std::vector<double>> variances, even_variances, odd_variances;
    for (const auto& [even, odd] : spread) {
      SeedSpread all = even;
      all.merge(odd);
      variances.push_back(all.variances());
      if (o_.seeds < 4) continue;
      even_variances.push_back(even.variances());
      odd_variances.push_back(odd.variances());
    }
    auto total = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); };
    for (size_t k = 0; k < rows.size(); ++k) {
      CompareRow& row = rows[k];
      const size_t j = k > 0 ? k - 1 : std::min(k + 1, spp_.size() - 1);
      row.error_rate = j == k ? 0.5 : variance_rate(total(variances[j]), total(variances[k]), spp_[j], spp_[k]);
      row.best_allocation_ratio = best_allocation_ratio(variances[k], row.error_rate);
      row.measured_allocation_ratio = measured_allocation_ratio(variances, spp_, k);
      if (o_.seeds < 4) continue;
      row.debiased_allocation_ratio = debiased_allocation_ratio(spread[k][0], spread[k][1], row.error_rate);
      const double apart = 0.5 * (measured_allocation_ratio(even_variances, spp_, k) +
                                  measured_allocation_ratio(odd_variances, spp_, k));
      row.debiased_measured_allocation_ratio = debiased_ratio(row.measured_allocation_ratio, apart,
                                                              spread[k][0].renders(), spread[k][1].renders());
    }
  }

  const CompareSettings& o_;
  std::vector<uint32_t> spp_;
  double reference_rmse_ = not_measured;
  OIIO::ImageBuf reference_;
  int width_, height_;
  Scene scene_;
  RayTracer tracer_;
  Lights lights_;
  SceneView view_;
  PathSettings path_;
};

}  // namespace

CompareResult run_compare(const CompareSettings& settings) {
  const Experiment experiment(settings);
  CompareResult result{experiment.reference_rmse(), {}};
  for (const Variant& v : variants(settings)) {
    experiment.uniform_rows(v, result.rows);
    experiment.adaptive_rows(v, result.rows);
  }
  return result;
}

}  // namespace pmj
