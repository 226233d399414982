#include "cli/options.h"

#include <charconv>
#include <fstream>
#include <limits>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <regex>

#include <sys/resource.h>
#include <stdexcept>

#include "film/film.h"
#include "render/adaptive.h"
#include "render/ray_tracer.h"
#include "samplers/sequence.h"

namespace pmj {

CLI::Validator sequence_validator() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        for (const auto& info : sequence_catalogue())
          if (info.name == name) return {};
        return "unknown sequence '" + name + "' (known: " + sequence_names() + ")";
      },
      "SEQUENCE");
}

std::pair<int, int> parse_resolution(const std::string& text) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"((\d{1,5})x(\d{1,5}))")))
    throw std::runtime_error("--res: expected WIDTHxHEIGHT, got '" + text + "'");
  int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 1 || h < 1 || w > 16384 || h > 16384)
    throw std::runtime_error("--res: width and height must be in 1..16384, got '" + text + "'");
  return {w, h};
}

namespace {

// The memory this process can have, in bytes: the least of the machine's available memory
// (MemAvailable), its cgroup's limit and its address-space limit; 0 where none can be read.
uint64_t available_memory() {
  uint64_t least = std::numeric_limits<uint64_t>::max();
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  uint64_t value;
  while (meminfo >> key >> value) {
    if (key == "MemAvailable:") least = std::min(least, value * 1024);
    meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  if (std::ifstream cgroup("/sys/fs/cgroup/memory.max"); cgroup >> value) least = std::min(least, value);  // "max": none
  if (rlimit limit{}; getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    least = std::min<uint64_t>(least, limit.rlim_cur);
  return least == std::numeric_limits<uint64_t>::max() ? 0 : least;
}

}  // namespace

void check_memory_for(int width, int height) {
  // Per pixel: the film's exact sums; 50 planes of 4 bytes while its EXR is written; an
  // adaptive pass's mean, variances and count (80 bytes) and error (4).
  constexpr uint64_t bytes_per_pixel = sizeof(PixelSums) + 50 * 4 + 84;
  const uint64_t needed = uint64_t(width) * uint64_t(height) * bytes_per_pixel, available = available_memory();
  if (available > 0 && needed > available)
    throw std::runtime_error("--res " + std::to_string(width) + "x" + std::to_string(height) + ": a render this size needs " +
                             std::to_string(needed >> 20) + " MiB (" + std::to_string(bytes_per_pixel) +
                             " bytes per pixel), more than the " + std::to_string(available >> 20) +
                             " MiB of memory available");
}

CLI::Validator multiple_of_four_validator() {
  return CLI::Validator([](std::string& t) -> std::string { return std::stoul(t) % 4 ? "must be a multiple of 4" : ""; },
                        "MULTIPLE OF 4");
}

void add_adaptive_options(CLI::App& command, uint32_t& min_spp, std::optional<int>& pool_radius, std::string& rule) {
  command.add_option("--adaptive-rule", rule,
                     "Adaptive: relative (the class difference over the square root of brightness, as Cycles' "
                     "below 1) or least-squares (the deviation of the pixel's mean over the square root of its "
                     "count: samples in proportion to each pixel's noise, for the least squared error; thresholds "
                     "on another scale)")
      ->check(CLI::IsMember(names_of(all_adaptive_rules, adaptive_rule_name)))
      ->capture_default_str();
  command.add_option("--min-spp", min_spp, "Adaptive: samples every pixel gets before any stops (a multiple of 4)")
      ->check(CLI::Range(4u, 1u << 24))
      ->check(multiple_of_four_validator())
      ->capture_default_str();
  command.add_option("--adaptive-pool", pool_radius,
                     "Adaptive: the window of (2r+1)^2 pixels a pixel's error is pooled over (0: its own). Relative rule: "
                     "the larger of its own error and the window's mean (default 1); least-squares: the window sets "
                     "the sequence's gain over independent samples (default 4)")
      ->check(CLI::Range(0, 8));
}

void add_intersection_option(CLI::App& command, std::string& intersection) {
  command.add_option("--intersection", intersection,
                     "How rays meet triangles: fast (Embree's default) or watertight (its robust mode: no ray "
                     "slips between triangles that share an edge, at some cost in speed)")
      ->check(CLI::IsMember(names_of(all_intersections, intersection_name)))
      ->capture_default_str();
}

void add_lighting_options(CLI::App& command, LightingOptions& lighting) {
  auto* env = command.add_option("--env", lighting.environment_file,
                                 "Environment map lighting the scene from afar: an equirectangular EXR or HDR, its "
                                 "top row up (+y), its centre toward -z");
  command.add_option("--env-rotate", lighting.environment_rotate, "Turn the environment about +y, in degrees")
      ->check(finite_range(-1e6, 1e6));
  command.add_option("--env-scale", lighting.environment_scale, "Multiply the environment's radiance")
      ->check(finite_range(0.0, 1e30));
  command
      .add_option_function<std::string>(
          "--env-constant",
          [&lighting](const std::string& text) {
            glm::vec3 c;
            char end;
            if (std::sscanf(text.c_str(), "%f,%f,%f%c", &c.x, &c.y, &c.z, &end) != 3 || !std::isfinite(c.x) ||
                !std::isfinite(c.y) || !std::isfinite(c.z) || c.x < 0 || c.y < 0 || c.z < 0)
              throw CLI::ValidationError("--env-constant",
                                         "expected R,G,B, three finite non-negative radiances, got '" + text + "'");
            lighting.environment_constant = c;
          },
          "A constant environment of radiance R,G,B")
      ->excludes(env);
  command
      .add_option_function<std::string>(
          "--env-sampling", [&lighting](const std::string& how) { lighting.environment_importance = how == "importance"; },
          "How light samples pick a map's directions: importance (by its luminance) or uniform (over the sphere: "
          "what importance sampling gains is measured against it)")
      ->check(CLI::IsMember({"importance", "uniform"}))
      ->default_str("importance");
  command.add_flag_callback(
      "--no-default-light", [&lighting] { lighting.default_light = false; },
      "Refuse a scene that has no light of its own and no --env, instead of lighting it with a constant white "
      "environment");
}

CLI::Validator finite_range(double min, double max) {
  const CLI::Range range(min, max);
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        double value;
        if (CLI::detail::lexical_cast(text, value) && std::isnan(value)) return "must be a number, got '" + text + "'";
        return range(text);
      },
      range.get_description());
}

CLI::Validator seed_validator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        uint64_t value;
        auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || error != std::errc() || end != text.data() + text.size())
          return "seed must be an integer in [0, 2^64), got '" + text + "'";
        return {};
      },
      "SEED");
}

}  // namespace pmj
