// `pmjtrace bench-render`: options in, the report out (bench/render_bench.h).
#include <memory>

#include "bench/render_bench.h"
#include "cli/commands.h"
#include "cli/options.h"

namespace pmj {

void add_bench_render_command(CLI::App& app) {
  struct Options {
    RenderBenchOptions bench;
    std::string resolution = "1024x1024";
  };
  auto o = std::make_shared<Options>();
  o->bench.scene = PMJTRACE_DEFAULT_SCENE;
  o->bench.sequences = {"pmj02", "sobol-owen", "random"};
  auto* cmd = app.add_subcommand(
      "bench-render", "Renderer speed against raw Embree rays, and where a path's time goes, on one scene");
  cmd->add_option("scene", o->bench.scene, "glTF scene (.gltf or .glb); default: the shipped Cornell box")
      ->capture_default_str();
  cmd->add_option("--res", o->resolution, "Image size WIDTHxHEIGHT, for every measurement")
      ->capture_default_str();
  cmd->add_option("--spp", o->bench.spp, "Samples per pixel of each timed renderer pass")
      ->check(CLI::Range(1u, 1u << 16))
      ->capture_default_str();
  cmd->add_option("--threads", o->bench.threads, "Threads of the parallel renderer timing (0: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--seconds", o->bench.seconds, "Minimum seconds per timing")
      ->check(finite_range(0.001, 60.0))
      ->capture_default_str();
  cmd->add_option("--sequences", o->bench.sequences, "Sequences the renderer is timed with")
      ->delimiter(',')
      ->check(sequence_validator())
      ->capture_default_str();
  cmd->callback([o] {
    RenderBenchOptions bench = o->bench;
    std::tie(bench.width, bench.height) = parse_resolution(o->resolution);
    check_memory_for(bench.width, bench.height);
    run_render_bench(bench);
  });
}

}  // namespace pmj
