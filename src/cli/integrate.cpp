// `pmjtrace integrate`: the funcsamp2D experiment. Prints 'n error' lines: the mean
// absolute error over the trials after n samples.
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "analysis/convergence.h"
#include "cli/commands.h"
#include "cli/options.h"

namespace pmj {

namespace {

struct IntegrateOptions {
  std::string function = "quarterdisk";
  std::string sequence = "pmj02";
  uint32_t count = 1024;
  uint32_t trials = 100;
  uint64_t seed = 1;
  uint32_t step = 4;
  double angle = 30.0;
  std::string points_file;
};

// Point sets in the format `pmjtrace points` writes: 'x y' per line (further columns and
// '#' comments ignored), a blank line between sets.
std::vector<std::vector<Point2>> read_point_sets(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<std::vector<Point2>> sets(1);
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      if (!sets.back().empty()) sets.emplace_back();
      continue;
    }
    std::istringstream fields(line);
    double x, y;
    if (!(fields >> x >> y) || !(x >= 0 && x < 1 && y >= 0 && y < 1))
      throw std::runtime_error(path + ":" + std::to_string(line_number) +
                               ": expected 'x y' with both in [0,1), got '" + line + "'");
    sets.back().push_back({float(x), float(y)});
  }
  if (sets.back().empty()) sets.pop_back();
  if (sets.empty()) throw std::runtime_error(path + ": no points");
  return sets;
}

void run_integrate(const IntegrateOptions& o) {
  Integrand f = find_integrand(o.function, o.angle);
  ConvergenceTable table;
  std::string source;
  if (o.points_file.empty()) {
    table = measure_convergence(make_sequence(o.sequence, o.seed), f, o.count, o.trials, o.step);
    source = "sequence " + o.sequence + ", seed " + std::to_string(o.seed);
  } else {
    auto sets = read_point_sets(o.points_file);
    table = measure_convergence(sets, f, o.step);
    source = "points from " + o.points_file;
  }
  std::printf("# %s: %s, reference %.17g\n", f.name.c_str(), f.description.c_str(), f.reference);
  std::printf("# %s, %zu trials\n", source.c_str(), table.errors.size());
  auto mean = table.mean_errors();
  for (size_t r = 0; r < table.n.size(); ++r) std::printf("%u %.9g\n", table.n[r], mean[r]);
  // The fit stops one power of two short of the end (see ConvergenceTable::slope).
  uint32_t top = 1;
  while (top * 2 <= table.n.back()) top *= 2;
  if (top / 2 >= 32)
    std::printf("# slope %.3f (fit over powers of two 16..%u, bootstrap sd %.3f)\n",
                table.slope(16, top / 2), top / 2, table.slope_bootstrap_sd(16, top / 2, 200, 1));
}

}  // namespace

void add_integrate_command(CLI::App& app) {
  auto o = std::make_shared<IntegrateOptions>();
  auto* cmd = app.add_subcommand(
      "integrate", "Mean absolute integration error over independent patterns, as 'n error' lines");
  std::string functions;
  for (const auto& f : integrands()) functions += (functions.empty() ? "" : ", ") + f.name;
  cmd->add_option("--function", o->function, "Test function: " + functions)
      ->check(CLI::IsMember([] {
        std::vector<std::string> names;
        for (const auto& f : integrands()) names.push_back(f.name);
        return names;
      }()))
      ->capture_default_str();
  cmd->add_option("--sequence", o->sequence, "Sequence name")
      ->check(sequence_validator())
      ->capture_default_str();
  cmd->add_option("--count", o->count, "Largest sample count")
      ->check(CLI::Range(1u, 1u << 24))
      ->capture_default_str();
  cmd->add_option("--trials", o->trials, "Independent patterns averaged")
      ->check(CLI::Range(1u, 1u << 20))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Sequence seed")
      ->check(seed_validator())
      ->capture_default_str();
  cmd->add_option("--step", o->step, "Print the error every STEP samples")
      ->check(CLI::Range(1u, 1u << 24))
      ->capture_default_str();
  cmd->add_option("--angle", o->angle, "Angle of the 'edge' function's line, in degrees")
      ->check(finite_range(-360.0, 360.0))
      ->capture_default_str();
  cmd->add_option("--points", o->points_file,
                  "Integrate the point sets of FILE ('x y' lines, sets separated by blank lines) "
                  "instead of a sequence");
  cmd->callback([o] { run_integrate(*o); });
}

}  // namespace pmj
