// `pmjtrace compare`: image error against a reference, per sequence and sample count,
// averaged over seeds, with the render time: the seed's "comparison of sequences".
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ctime>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "adaptive.h"
#include "allocation_bound.h"
#include "commands.h"
#include "error_distribution.h"
#include "exr_output.h"
#include "gltf_scene.h"
#include "image_decoding.h"
#include "renderer.h"

namespace pmj {

namespace {

struct CompareOptions {
  std::string scene = PMJTRACE_DEFAULT_SCENE;
  std::string reference;
  std::vector<std::string> sequences = {"random", "halton-owen", "sobol-owen", "pmj02"};
  std::vector<uint32_t> spp = {1, 2, 4, 8, 16, 32, 64, 128, 256};
  uint32_t seeds = 4;
  bool fixed_pixel = false;
  int max_depth = 5;
  int roulette_depth = 3;
  std::vector<std::string> pairings;  // empty: each sequence's default_pairing, unlabelled
  std::vector<std::string> screen_spaces = {"independent"};
  std::vector<double> adaptive;  // thresholds
  uint32_t min_spp = 16;
  std::optional<int> adaptive_pool;
  std::string adaptive_rule = "relative";
  std::string csv;
};

// Seconds of CPU time used by all of the process's threads.
double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The reference's own predicted error, from its variance layer: it adds in quadrature to
// every RMSE measured against it. NaN for a reference without one (made elsewhere).
double reference_rmse(const std::string& path, const OIIO::ImageSpec& spec) {
  if (spec.channelindex("variance.R") < 0 && spec.channelindex("state.A.count") < 0)
    return std::numeric_limits<double>::quiet_NaN();
  ImageMetadata unused;
  PixelEstimates reference = read_pixel_estimates(path, unused);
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

struct Row {
  std::string sequence;  // "NAME[/pairing=P][/screen=S][/adaptive=T]"
  double spp;            // their mean spp
  double rmse_mean, rmse_std, seconds_mean, samples_per_second, cpu_seconds_mean;
  double blurred_rmse_mean, blurred_rmse_std, low_frequency_power_mean, low_frequency_power_std;  // error_distribution.h
  // Uniform rows over two seeds or more (else NaN): the rate alpha at which the pixels'
  // variance falls (as n^(-2 alpha)), and the RMSE ratio of the best allocation at that rate;
  // over four or more, that ratio with the bias of the seeds' noise taken out. The same
  // with no model, from the pixels' variances measured at every count of the row's sequence.
  double error_rate = std::numeric_limits<double>::quiet_NaN();
  double best_allocation_ratio = std::numeric_limits<double>::quiet_NaN();
  double debiased_allocation_ratio = std::numeric_limits<double>::quiet_NaN();
  double measured_allocation_ratio = std::numeric_limits<double>::quiet_NaN();
  double debiased_measured_allocation_ratio = std::numeric_limits<double>::quiet_NaN();
};

// The rate at which the total variance falls from count a to count b: alpha in n^(-2 alpha).
// Where noise makes it rise, the rate of independent samples, 1/2.
double variance_rate(double variance_a, double variance_b, double a, double b) {
  const double alpha = -0.5 * std::log(variance_b / variance_a) / std::log(b / a);
  return std::isfinite(alpha) && alpha > 0 ? alpha : 0.5;
}

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return sum / double(v.size());
}

double standard_deviation(const std::vector<double>& v, double mean) {
  if (v.size() < 2) return 0.0;
  double sum = 0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return std::sqrt(sum / double(v.size() - 1));
}

void run_compare(const CompareOptions& o) {
  std::vector<uint32_t> spp = o.spp;
  std::sort(spp.begin(), spp.end());
  spp.erase(std::unique(spp.begin(), spp.end()), spp.end());
  double floor;
  OIIO::ImageBuf reference = read_reference(o.reference, floor);
  const int width = reference.spec().width, height = reference.spec().height;
  SceneLoadOptions load_options;
  load_options.decode_image = decode_image_with_oiio;
  std::vector<std::string> warnings;
  Scene scene = load_gltf_scene(o.scene, load_options, warnings);
  for (const auto& w : warnings) std::fprintf(stderr, "pmjtrace: warning: %s\n", w.c_str());
  RayTracer tracer(scene);
  Lights lights(scene);
  SceneView view{scene, tracer, lights};
  PathSettings settings{o.max_depth, o.roulette_depth, LightStrategy::mis};
  const PixelSampling pixel = o.fixed_pixel ? PixelSampling::centre : PixelSampling::box;

  // Every sequence with every pairing and screen-space mode, checked before anything is
  // rendered. The default pairing, and a lone default screen-space mode, leave the label alone.
  struct Variant {
    std::string name, label;
    SampleLayout layout;
  };
  std::vector<Variant> variants;
  const bool label_pairing = !o.pairings.empty();
  const std::vector<std::string> pairings = label_pairing ? o.pairings : std::vector<std::string>{""};
  const bool label_screen = o.screen_spaces != std::vector<std::string>{"independent"};
  for (const auto& name : o.sequences)
    for (const auto& pairing_text : pairings)
      for (const auto& screen_text : o.screen_spaces) {
        Sequence sequence = make_sequence(name, 1);
        const Pairing pairing = pairing_text.empty() ? default_pairing(sequence) : *parse_pairing(pairing_text);
        ScreenSpace screen = *parse_screen_space(screen_text);
        if (!supports_pairing(sequence, pairing))
          throw std::runtime_error("--pairings: " + name + " cannot be paired '" + pairing_text + "'");
        if (!supports_screen_space(sequence, screen))
          throw std::runtime_error("--screen-spaces: " + name + " loses its strata under '" + screen_text + "'");
        std::string label = name;
        if (label_pairing) label += "/pairing=" + pairing_text;
        if (label_screen) label += "/screen=" + screen_text;
        variants.push_back({name, label, {pixel, pairing, screen}});
      }

  std::vector<Row> rows;
  for (const auto& [name, label, layout] : variants) {
    // rmse[k][s], seconds[k][s]: at spp[k] for seed s + 1.
    std::vector<std::vector<double>> rmse(spp.size()), seconds(spp.size()), cpu(spp.size()), blurred(spp.size()),
        low_power(spp.size());
    // spread[k][parity]: over the even and the odd seeds. 96 bytes per pixel and count, so
    // only where there is a spread to measure.
    std::vector<std::array<SeedSpread, 2>> spread(
        o.seeds >= 2 ? spp.size() : 0, {SeedSpread(size_t(width) * height), SeedSpread(size_t(width) * height)});
    for (uint32_t s = 0; s < o.seeds; ++s) {
      Sequence sequence = make_sequence(name, s + 1);
      Film film(width, height);
      double elapsed = 0, elapsed_cpu = 0;
      uint32_t done = 0;
      for (size_t k = 0; k < spp.size(); ++k) {
        auto start = std::chrono::steady_clock::now();
        double start_cpu = cpu_seconds();
        render_pass(view, sequence, settings, film, spp[k] - done, layout);
        elapsed += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        elapsed_cpu += cpu_seconds() - start_cpu;
        done = spp[k];
        if (!spread.empty()) spread[k][s % 2].add(film);
        ErrorDistribution error = error_distribution(film_image(film), reference);
        rmse[k].push_back(error.rmse);
        blurred[k].push_back(error.blurred_rmse);
        low_power[k].push_back(error.low_frequency_power);
        seconds[k].push_back(elapsed);
        cpu[k].push_back(elapsed_cpu);
      }
    }
    // Per count: over all seeds, and over the even and the odd ones where each has two.
    std::vector<std::vector<double>> variances, even_variances, odd_variances;
    for (const auto& [even, odd] : spread) {
      SeedSpread all = even;
      all.merge(odd);
      variances.push_back(all.variances());
      if (o.seeds < 4) continue;
      even_variances.push_back(even.variances());
      odd_variances.push_back(odd.variances());
    }
    const size_t first_row = rows.size();
    for (size_t k = 0; k < spp.size(); ++k) {
      double m = mean(rmse[k]), sd = standard_deviation(rmse[k], m);
      double t = mean(seconds[k]);
      double b = mean(blurred[k]), l = mean(low_power[k]);
      rows.push_back({label, double(spp[k]), m, sd, t, double(spp[k]) * width * height / t, mean(cpu[k]), b,
                      standard_deviation(blurred[k], b), l, standard_deviation(low_power[k], l)});
      if (spread.empty()) continue;
      Row& row = rows[first_row + k];
      const size_t j = k > 0 ? k - 1 : std::min(k + 1, spp.size() - 1);
      auto total = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); };
      row.error_rate = j == k ? 0.5 : variance_rate(total(variances[j]), total(variances[k]), spp[j], spp[k]);
      row.best_allocation_ratio = best_allocation_ratio(variances[k], row.error_rate);
      row.measured_allocation_ratio = measured_allocation_ratio(variances, spp, k);
      if (o.seeds < 4) continue;
      row.debiased_allocation_ratio = debiased_allocation_ratio(spread[k][0], spread[k][1], row.error_rate);
      const double apart = 0.5 * (measured_allocation_ratio(even_variances, spp, k) +
                                  measured_allocation_ratio(odd_variances, spp, k));
      row.debiased_measured_allocation_ratio = debiased_ratio(row.measured_allocation_ratio, apart,
                                                              spread[k][0].renders(), spread[k][1].renders());
    }
    // Adaptive renders up to the largest count, each from scratch: one row per threshold.
    for (double threshold : o.adaptive) {
      const AdaptiveRule rule = *parse_adaptive_rule(o.adaptive_rule);
      const AdaptiveSettings adaptive{threshold, o.min_spp, spp.back(), o.adaptive_pool.value_or(default_pool_radius(rule)),
                                      rule};
      std::vector<double> errors, times, cpus, samples, blurred, low_power;
      for (uint32_t s = 0; s < o.seeds; ++s) {
        Sequence sequence = make_sequence(name, s + 1);
        Film film(width, height);
        auto start = std::chrono::steady_clock::now();
        double start_cpu = cpu_seconds();
        std::vector<float> pixel_errors;
        while (adaptive_pass(view, sequence, settings, film, adaptive, layout, pixel_errors).samples > 0) {}
        times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        cpus.push_back(cpu_seconds() - start_cpu);
        ErrorDistribution error = error_distribution(film_image(film), reference);
        errors.push_back(error.rmse);
        blurred.push_back(error.blurred_rmse);
        low_power.push_back(error.low_frequency_power);
        samples.push_back(double(film.samples()));
      }
      char threshold_text[64];
      std::snprintf(threshold_text, sizeof threshold_text, "%s/adaptive=%g",
                    o.adaptive_rule == "relative" ? "" : "/least-squares", threshold);
      double m = mean(errors), t = mean(times);
      rows.push_back({label + threshold_text, mean(samples) / (double(width) * height), m, standard_deviation(errors, m), t,
                      mean(samples) / t, mean(cpus), mean(blurred), standard_deviation(blurred, mean(blurred)),
                      mean(low_power), standard_deviation(low_power, mean(low_power))});
    }
  }

  std::printf("the reference's own predicted RMSE: %.3g\n", floor);
  std::printf("blurred rmse: after a Gaussian blur of 1 pixel; low power: the error's power below 1/8 cycle per "
              "pixel over its mean (white noise = 1)\n");
  if (o.seeds >= 2)
    std::printf("best alloc: the RMSE ratio an oracle's allocation of the same samples to pixels would reach, with "
                "each pixel's variance falling as n^(-2 alpha), alpha measured over the seeds; it comes out low "
                "by about c / (seeds - 1), and debiased takes that out, c measured from half of the seeds; "
                "measured: the same with no model, each pixel's count chosen among the --spp counts from its "
                "variance measured at each (a lower bound for a sampler that stops pixels at those counts)\n");
  std::printf("%-30s %8s %12s %12s %10s %10s %12s %12s %9s %6s %10s %8s %8s %8s\n", "sequence", "spp", "rmse",
              "rmse sd", "seconds", "cpu s", "Msamples/s", "blurred rmse", "low power", "alpha", "best alloc",
              "debiased", "measured", "debiased");
  for (const Row& r : rows)
    std::printf("%-30s %8.6g %12.6g %12.3g %10.3f %10.3f %12.3f %12.6g %9.3f %6.2f %10.3f %8.3f %8.3f %8.3f\n",
                r.sequence.c_str(), r.spp, r.rmse_mean, r.rmse_std, r.seconds_mean, r.cpu_seconds_mean,
                r.samples_per_second * 1e-6, r.blurred_rmse_mean, r.low_frequency_power_mean, r.error_rate,
                r.best_allocation_ratio, r.debiased_allocation_ratio, r.measured_allocation_ratio,
                r.debiased_measured_allocation_ratio);
  if (!o.csv.empty()) {
    std::string temporary = o.csv + ".partial";
    {
      std::ofstream out(temporary);
      out << "scene,sequence,spp,seeds,rmse_mean,rmse_std,seconds_mean,samples_per_s,cpu_seconds_mean,reference_rmse,"
             "blurred_rmse_mean,blurred_rmse_std,low_frequency_power_mean,low_frequency_power_std,error_rate,"
             "best_allocation_ratio,debiased_allocation_ratio,measured_allocation_ratio,debiased_measured_allocation_ratio\n";
      out.precision(9);
      for (const Row& r : rows)
        out << o.scene << ',' << r.sequence << ',' << r.spp << ',' << o.seeds << ',' << r.rmse_mean << ','
            << r.rmse_std << ',' << r.seconds_mean << ',' << r.samples_per_second << ',' << r.cpu_seconds_mean << ','
            << floor << ',' << r.blurred_rmse_mean << ',' << r.blurred_rmse_std << ',' << r.low_frequency_power_mean
            << ',' << r.low_frequency_power_std << ',' << r.error_rate << ',' << r.best_allocation_ratio
            << ',' << r.debiased_allocation_ratio << ',' << r.measured_allocation_ratio << ','
            << r.debiased_measured_allocation_ratio << '\n';
      if (!out) throw std::runtime_error(o.csv + ": cannot write");
    }
    std::filesystem::rename(temporary, o.csv);
  }
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  auto* cmd = app.add_subcommand(
      "compare", "RMSE against a reference image per sequence and spp, averaged over seeds, with render time");
  cmd->add_option("scene", o->scene, "glTF scene; default: the shipped Cornell box")->capture_default_str();
  cmd->add_option("--reference", o->reference, "Reference EXR (its size sets the resolution)")->required();
  cmd->add_option("--sequences", o->sequences, "Sequences to compare")
      ->delimiter(',')
      ->check(sequence_validator())
      ->capture_default_str();
  cmd->add_option("--spp", o->spp, "Sample counts, each reached progressively from the last")
      ->delimiter(',')
      ->check(CLI::Range(1u, 1u << 24))
      ->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "Seeds averaged (1..K)")->check(CLI::Range(1u, 4096u))->capture_default_str();
  cmd->add_flag("--fixed-pixel", o->fixed_pixel, "Sample every pixel at its centre");
  cmd->add_option("--pairings", o->pairings,
                  "Pairings of the pixel's pattern with the others to compare (naive, shuffled, stratified); "
                  "given, rows are labelled NAME/pairing=P. Default: each sequence's own, as render's")
      ->delimiter(',')
      ->check(CLI::IsMember({"naive", "shuffled", "stratified"}));
  cmd->add_option("--screen-spaces", o->screen_spaces,
                  "Screen-space modes to compare (independent, blocks, blue-noise); rows other than a lone "
                  "'independent' are labelled NAME/screen=S")
      ->delimiter(',')
      ->check(CLI::IsMember({"independent", "blocks", "blue-noise"}))
      ->capture_default_str();
  cmd->add_option("--max-depth", o->max_depth, "Maximum path segments")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--roulette-depth", o->roulette_depth, "Russian roulette after this many segments (0: off)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  cmd->add_option("--adaptive", o->adaptive,
                  "Also render adaptively with these thresholds (up to the largest --spp); their rows give the "
                  "mean spp")
      ->delimiter(',')
      ->check(CLI::Range(1e-9, 1e9));
  add_adaptive_options(*cmd, o->min_spp, o->adaptive_pool, o->adaptive_rule);
  cmd->add_option("--csv", o->csv, "Also write the rows as CSV");
  cmd->callback([o] { run_compare(*o); });
}

}  // namespace pmj
