// The pmjtrace subcommands; each adds itself to the application.
#pragma once

#include <CLI/CLI.hpp>

namespace pmj {

void add_points_command(CLI::App& app);
void add_integrate_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_bench_render_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_reference_commands(CLI::App& app);  // reference, check
void add_merge_command(CLI::App& app);

}  // namespace pmj
