#include "cli/commands.h"

namespace pmj {

void add_all_commands(CLI::App& app, PassObserver observer) {
  app.require_subcommand(1);
  add_points_command(app);
  add_integrate_command(app);
  add_bench_command(app);
  add_bench_render_command(app);
  add_render_command(app, std::move(observer));
  add_compare_command(app);
  add_reference_commands(app);
  add_merge_command(app);
}

}  // namespace pmj
