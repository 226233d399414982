// `pmjtrace points`: the samples of one or more patterns, one point a line.
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "samplers/sequence.h"

namespace pmj {

namespace {

struct PointsOptions {
  std::string sequence = "pmj02";
  uint32_t count = 256;
  uint64_t seed = 1;
  uint32_t patterns = 1;
  uint32_t dimension = 0;
  bool classes = false;
};

void run_points(const PointsOptions& o) {
  Sequence sequence = make_sequence(o.sequence, o.seed);
  std::visit(
      [&](const auto& seq) {
        for (uint32_t p = 0; p < o.patterns; ++p) {
          if (p) std::printf("\n");
          auto pattern = seq.pattern(p, o.dimension);
          for (uint32_t i = 0; i < o.count; ++i) {
            Point2 s = pattern.sample(i);
            // %.17g: a float printed with 9 digits can come back as a double on the other
            // side of a stratum boundary.
            if (o.classes)
              std::printf("%.17g %.17g %d\n", double(s.x), double(s.y), pattern.sample_class(i));
            else
              std::printf("%.17g %.17g\n", double(s.x), double(s.y));
          }
        }
      },
      sequence);
}

}  // namespace

void add_points_command(CLI::App& app) {
  auto o = std::make_shared<PointsOptions>();
  auto* cmd = app.add_subcommand(
      "points",
      "Print samples as 'x y' lines ('x y class' with --classes, class 0 = A, 1 = B); "
      "patterns are separated by a blank line");
  cmd->add_option("--sequence", o->sequence, "Sequence name")
      ->check(sequence_validator())
      ->capture_default_str();
  cmd->add_option("--count", o->count, "Samples per pattern")
      ->check(CLI::Range(1u, 1u << 26))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Sequence seed")
      ->check(seed_validator())
      ->capture_default_str();
  cmd->add_option("--patterns", o->patterns, "Number of patterns (domains 0, 1, ...)")
      ->check(CLI::Range(1u, 1u << 20))
      ->capture_default_str();
  cmd->add_option("--dimension", o->dimension, "Dimension pair of the patterns")
      ->capture_default_str();
  cmd->add_flag("--classes", o->classes, "Print each sample's class");
  cmd->callback([o] { run_points(*o); });
}

}  // namespace pmj
