// `pmjtrace bench`: options in, the table out (bench/sequence_bench.h).
#include <memory>

#include "bench/sequence_bench.h"
#include "cli/commands.h"
#include "cli/options.h"

namespace pmj {

void add_bench_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> sequences;
    double seconds = 0.2;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("bench", "Single-thread generation and random-access speed");
  cmd->add_option("--sequences", o->sequences, "Sequences to measure (default: all)")
      ->delimiter(',')
      ->check(sequence_validator());
  cmd->add_option("--seconds", o->seconds, "Minimum seconds per measurement")
      ->check(finite_range(0.001, 60.0))
      ->capture_default_str();
  cmd->callback([o] { run_sequence_bench(o->sequences, o->seconds); });
}

}  // namespace pmj
