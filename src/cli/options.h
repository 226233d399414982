// What the commands share: option validators and parsers, and the exit status a command
// can ask for.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "render/scene_lighting.h"

namespace pmj {

// Thrown by a command to end the program with `status` after it has finished cleanly
// (an interrupted render exits with 130, as shells expect after SIGINT).
struct ExitStatus {
  int status;
};

// The names of every value of an enum, for CLI::IsMember: `names_of(all_pairings, pairing_name)`.
template <class Values, class Name>
std::vector<std::string> names_of(const Values& values, Name name) {
  std::vector<std::string> names;
  for (auto v : values) names.emplace_back(name(v));
  return names;
}

// A validator accepting the registered sequence names.
CLI::Validator sequence_validator();
// "WIDTHxHEIGHT" with both in 1..16384; throws naming --res otherwise.
std::pair<int, int> parse_resolution(const std::string& text);

// Throws naming --res when an image of width x height would need more memory than the
// machine has available: the film, the EXR's planes while it is written, and adaptive
// sampling's per-pixel estimates.
void check_memory_for(int width, int height);

// A validator for sample counts that keep the two classes equal: multiples of 4.
CLI::Validator multiple_of_four_validator();

// --min-spp, --adaptive-pool and --adaptive-rule, shared by the commands that sample
// adaptively.
// `pool_radius` stays empty unless given: each rule has its own (default_pool_radius).
void add_adaptive_options(CLI::App& command, uint32_t& min_spp, std::optional<int>& pool_radius, std::string& rule);

// --intersection watertight|fast, shared by render and compare.
void add_intersection_option(CLI::App& command, std::string& intersection);

// --env, --env-rotate, --env-scale, --env-constant, --env-sampling and --no-default-light,
// shared by the commands that render.
void add_lighting_options(CLI::App& command, LightingOptions& lighting);

// CLI::Range for floating-point options that also refuses NaN, which passes CLI::Range
// (every comparison with it is false).
CLI::Validator finite_range(double min, double max);

// A validator for seeds: non-negative integers (CLI11 would wrap "-3" around silently).
CLI::Validator seed_validator();

}  // namespace pmj
