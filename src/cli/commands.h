// The pmjtrace subcommands; each adds itself to the application.
#pragma once

#include <cstdint>
#include <functional>

#include <CLI/CLI.hpp>

namespace pmj {

// What `render` reports after each pass, for a program that runs the commands in process
// (the Python module): the pass, the samples per pixel done of the total (uniform renders,
// counted from the start of the range; adaptive ones, the most any pixel has), the rate, the
// time left, and the share of converged pixels (adaptive renders; -1 otherwise).
struct PassReport {
  int pass;
  uint32_t done, total;
  double samples_per_second, eta_seconds, converged;
};
// Returns false to end the render after this pass (its file written, as after --time-limit).
using PassObserver = std::function<bool(const PassReport&)>;

// Every command of the pmjtrace executable.
void add_all_commands(CLI::App& app, PassObserver observer = {});

void add_points_command(CLI::App& app);
void add_integrate_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_bench_render_command(CLI::App& app);
void add_render_command(CLI::App& app, PassObserver observer = {});
void add_compare_command(CLI::App& app);
void add_reference_commands(CLI::App& app);  // reference, check
void add_merge_command(CLI::App& app);

}  // namespace pmj
