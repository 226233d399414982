// `pmjtrace compare`: options in, the experiment (analysis/compare.h), its rows out as a
// table and, if asked, as CSV.
#include <cstdio>
#include <fstream>
#include <memory>

#include "analysis/compare.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "film/atomic_file.h"

namespace pmj {

namespace {

void print_rows(const CompareResult& result, uint32_t seeds) {
  std::printf("the reference's own predicted RMSE: %.3g\n", result.reference_rmse);
  std::printf("blurred rmse: after a Gaussian blur of 1 pixel; low power: the error's power below 1/8 cycle per "
              "pixel over its mean (white noise = 1)\n");
  if (seeds >= 2)
    std::printf("best alloc: the RMSE ratio an oracle's allocation of the same samples to pixels would reach, with "
                "each pixel's variance falling as n^(-2 alpha), alpha measured over the seeds; it comes out low "
                "by about c / (seeds - 1), and debiased takes that out, c measured from half of the seeds; "
                "measured: the same with no model, each pixel's count chosen among the --spp counts from its "
                "variance measured at each (a lower bound for a sampler that stops pixels at those counts)\n");
  std::printf("%-30s %8s %12s %12s %10s %10s %12s %12s %9s %6s %10s %8s %8s %8s\n", "sequence", "spp", "rmse",
              "rmse sd", "seconds", "cpu s", "Msamples/s", "blurred rmse", "low power", "alpha", "best alloc",
              "debiased", "measured", "debiased");
  for (const CompareRow& r : result.rows)
    std::printf("%-30s %8.6g %12.6g %12.3g %10.3f %10.3f %12.3f %12.6g %9.3f %6.2f %10.3f %8.3f %8.3f %8.3f\n",
                r.sequence.c_str(), r.spp, r.rmse_mean, r.rmse_std, r.seconds_mean, r.cpu_seconds_mean,
                r.samples_per_second * 1e-6, r.blurred_rmse_mean, r.low_frequency_power_mean, r.error_rate,
                r.best_allocation_ratio, r.debiased_allocation_ratio, r.measured_allocation_ratio,
                r.debiased_measured_allocation_ratio);
}

void write_csv(const std::string& path, const CompareSettings& o, const CompareResult& result) {
  write_atomically(path, "", [&](const std::string& temporary) {
    std::ofstream out(temporary);
    out << "scene,sequence,spp,seeds,rmse_mean,rmse_std,seconds_mean,samples_per_s,cpu_seconds_mean,reference_rmse,"
           "blurred_rmse_mean,blurred_rmse_std,low_frequency_power_mean,low_frequency_power_std,error_rate,"
           "best_allocation_ratio,debiased_allocation_ratio,measured_allocation_ratio,debiased_measured_allocation_ratio\n";
    out.precision(9);
    for (const CompareRow& r : result.rows)
      out << o.scene << ',' << r.sequence << ',' << r.spp << ',' << o.seeds << ',' << r.rmse_mean << ','
          << r.rmse_std << ',' << r.seconds_mean << ',' << r.samples_per_second << ',' << r.cpu_seconds_mean << ','
          << result.reference_rmse << ',' << r.blurred_rmse_mean << ',' << r.blurred_rmse_std << ','
          << r.low_frequency_power_mean << ',' << r.low_frequency_power_std << ',' << r.error_rate << ','
          << r.best_allocation_ratio << ',' << r.debiased_allocation_ratio << ',' << r.measured_allocation_ratio
          << ',' << r.debiased_measured_allocation_ratio << '\n';
    if (!out) throw std::runtime_error("the CSV");
  });
}

}  // namespace

void add_compare_command(CLI::App& app) {
  struct Options {
    CompareSettings settings;
    bool fixed_pixel = false;
    std::vector<std::string> pairings, screen_spaces = {"independent"};
    std::string adaptive_rule = "relative", csv;
    std::string intersection{intersection_name(default_intersection)};
  };
  auto o = std::make_shared<Options>();
  CompareSettings& s = o->settings;
  s.scene = PMJTRACE_DEFAULT_SCENE;
  s.sequences = {"random", "halton-owen", "sobol-owen", "pmj02"};
  s.spp = {1, 2, 4, 8, 16, 32, 64, 128, 256};
  auto* cmd = app.add_subcommand(
      "compare", "RMSE against a reference image per sequence and spp, averaged over seeds, with render time");
  cmd->add_option("scene", s.scene, "glTF scene; default: the shipped Cornell box")->capture_default_str();
  cmd->add_option("--reference", s.reference, "Reference EXR (its size sets the resolution)")->required();
  cmd->add_option("--sequences", s.sequences, "Sequences to compare")
      ->delimiter(',')
      ->check(sequence_validator())
      ->capture_default_str();
  cmd->add_option("--spp", s.spp, "Sample counts, each reached progressively from the last")
      ->delimiter(',')
      ->check(CLI::Range(1u, 1u << 24))
      ->capture_default_str();
  cmd->add_option("--seeds", s.seeds, "Seeds averaged (1..K)")->check(CLI::Range(1u, 4096u))->capture_default_str();
  cmd->add_flag("--fixed-pixel", o->fixed_pixel, "Sample every pixel at its centre");
  cmd->add_option("--pairings", o->pairings,
                  "Pairings of the pixel's pattern with the others to compare (naive, shuffled, stratified); "
                  "given, rows are labelled NAME/pairing=P. Default: each sequence's own, as render's")
      ->delimiter(',')
      ->check(CLI::IsMember(names_of(all_pairings, pairing_name)));
  cmd->add_option("--screen-spaces", o->screen_spaces,
                  "Screen-space modes to compare (independent, blocks, blue-noise); rows other than a lone "
                  "'independent' are labelled NAME/screen=S")
      ->delimiter(',')
      ->check(CLI::IsMember(names_of(all_screen_spaces, screen_space_name)))
      ->capture_default_str();
  cmd->add_option("--max-depth", s.max_depth, "Maximum path segments")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--roulette-depth", s.roulette_depth, "Russian roulette after this many segments (0: off)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  cmd->add_option("--adaptive", s.adaptive,
                  "Also render adaptively with these thresholds (up to the largest --spp); their rows give the "
                  "mean spp")
      ->delimiter(',')
      ->check(finite_range(1e-9, 1e9));
  add_adaptive_options(*cmd, s.min_spp, s.adaptive_pool, o->adaptive_rule);
  add_intersection_option(*cmd, o->intersection);
  add_lighting_options(*cmd, s.lighting);
  cmd->add_option_function<std::string>(
         "--bsdf-sampling", [&s](const std::string& how) { s.visible_normals = how == "vndf"; },
         "How glossy surfaces sample directions: vndf (the specular lobe by its visible normals, mixed with the "
         "diffuse one's cosine) or cosine (every direction from the cosine: what VNDF sampling gains is measured "
         "against it)")
      ->check(CLI::IsMember({"vndf", "cosine"}))
      ->default_str("vndf");
  cmd->add_option("--csv", o->csv, "Also write the rows as CSV");
  cmd->callback([o] {
    CompareSettings settings = o->settings;
    settings.pixel = o->fixed_pixel ? PixelSampling::centre : PixelSampling::box;
    settings.pairings.clear();
    for (const auto& name : o->pairings) settings.pairings.push_back(*parse_pairing(name));
    settings.screen_spaces.clear();
    for (const auto& name : o->screen_spaces) settings.screen_spaces.push_back(*parse_screen_space(name));
    settings.adaptive_rule = *parse_adaptive_rule(o->adaptive_rule);
    settings.intersection = *parse_intersection(o->intersection);
    const CompareResult result = run_compare(settings);
    print_rows(result, settings.seeds);
    if (!o->csv.empty()) write_csv(o->csv, settings, result);
  });
}

}  // namespace pmj
