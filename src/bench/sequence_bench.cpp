// bench: single-thread speed of every sequence, with `random` as the floor,
// all measured in one run so that the ratios are meaningful on a noisy machine.
#include "bench/sequence_bench.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "bench/timing.h"
#include "samplers/sequence.h"

namespace pmj {

namespace {

// Keeps the compiler from discarding the work whose time we measure.
volatile float sink;

struct Figures {
  double generate[3];  // seconds per sample at the sizes below
  double draw;         // seconds per 2D draw from a prepared pattern, random index
  double setup_draw;   // seconds per pattern setup plus one draw
  size_t table_bytes;
};
constexpr uint32_t generation_sizes[3] = {4096, 65536, 1u << 20};

template <class S>
Figures measure(const S& seq, double min_seconds) {
  Figures f{};
  std::vector<Point2> out(generation_sizes[2]);
  for (int k = 0; k < 3; ++k) {
    uint32_t n = generation_sizes[k];
    // Blue-noise generation is too slow for a million points, and its tables hold 4096.
    if constexpr (requires { S::blue_noise; })
      if (S::blue_noise && n > 65536) continue;
    uint64_t r = 0;  // a fresh sequence each time
    f.generate[k] = 1 / best_rate(min_seconds, n, [&] {
      if constexpr (requires { S::kind; }) {
        auto table = generate_progressive_jittered(S::kind, n, ++r);
        sink = to_unit_float(table[n - 1][0]);
      } else {
        auto pattern = seq.pattern(++r, 0);
        for (uint32_t i = 0; i < n; ++i) out[i] = pattern.sample(i);
        sink = out[n - 1].x;
      }
    });
  }
  // Random access: many patterns, indices spread over 2^16 (65536 samples per pixel).
  constexpr uint32_t patterns = 1024, draws = 1u << 16;
  SplitMix64 rng(1);
  std::vector<typename S::Pattern> prepared;
  std::vector<uint64_t> domains(patterns);
  std::vector<uint32_t> dimensions(patterns), indices(draws);
  for (uint32_t p = 0; p < patterns; ++p) {
    domains[p] = rng.next();
    dimensions[p] = rng.below(16);
    prepared.push_back(seq.pattern(domains[p], dimensions[p]));
  }
  for (uint32_t& i : indices) i = rng.below(1u << 16);
  f.draw = 1 / best_rate(min_seconds, draws, [&] {
    float acc = 0;
    for (uint32_t k = 0; k < draws; ++k) {
      Point2 p = prepared[k % patterns].sample(indices[k]);
      acc += p.x + p.y;
    }
    sink = acc;
  });
  f.setup_draw = 1 / best_rate(min_seconds, draws, [&] {
    float acc = 0;
    for (uint32_t k = 0; k < draws; ++k) {
      uint32_t p = k % patterns;
      Point2 s = seq.pattern(domains[p], dimensions[p]).sample(indices[k]);
      acc += s.x + s.y;
    }
    sink = acc;
  });
  if constexpr (requires { S::kind; }) {
    const auto& tables = JitterTables::get(S::kind);
    f.table_bytes = size_t(tables.size()) * tables.count() * sizeof(FixedPoint2);
  }
  return f;
}


}  // namespace

void run_sequence_bench(const std::vector<std::string>& sequences, double seconds) {
  std::vector<std::string> names = sequences;
  if (names.empty())
    for (const auto& info : sequence_catalogue()) names.emplace_back(info.name);
  auto floor = std::get<RandomSequence>(make_sequence("random", 1));
  Figures random = measure(floor, seconds);

  std::printf(
      "single thread. gen N: the first N samples of one pattern (table sequences: the table\n"
      "generator itself; 0: not measured). draw: one 2D sample of a prepared pattern at a\n"
      "random index below 2^16. +setup: the pattern built for each draw. ratio: time over\n"
      "the time of random.\n\n");
  std::printf("%-12s %9s %9s %9s  %9s %6s  %9s %6s  %9s %6s\n", "sequence", "gen 4096", "gen 65536",
              "gen 2^20", "draw", "ratio", "+setup", "ratio", "table", "");
  std::printf("%-12s %9s %9s %9s  %9s %6s  %9s %6s  %9s\n", "", "Msmp/s", "Msmp/s", "Msmp/s",
              "Mdraw/s", "", "Mdraw/s", "", "MiB");
  for (const auto& name : names) {
    Sequence seq = make_sequence(name, 1);
    Figures f = std::visit([&](const auto& s) { return measure(s, seconds); }, seq);
    auto rate = [](double seconds) { return seconds > 0 ? 1e-6 / seconds : 0.0; };
    std::printf("%-12s %9.3g %9.3g %9.3g  %9.1f %6.2f  %9.1f %6.2f  %9.2f\n", name.c_str(),
                rate(f.generate[0]), rate(f.generate[1]), rate(f.generate[2]), 1e-6 / f.draw,
                f.draw / random.draw, 1e-6 / f.setup_draw, f.setup_draw / random.setup_draw,
                double(f.table_bytes) / (1 << 20));
    std::printf("%-12s %9s %9s %9s  %9.2f ns\n", "", "", "", "", 1e9 * f.draw);
  }
}

}  // namespace pmj
