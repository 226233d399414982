// bench: single-thread speed of every sequence, with `random` as the floor,
// all measured in one run so that the ratios are meaningful on a noisy machine.
#include "bench/sequence_bench.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>
#include <memory>
#include <span>
#include <vector>

#include "bench/timing.h"
#include "samplers/batched_draws.h"
#include "samplers/sequence.h"

namespace pmj {

namespace {

// Keeps the compiler from discarding the work whose time we measure.
volatile float sink;
// What the draw loops keep of each point: its bits, xored. An integer xor costs a cycle; a
// float sum would chain each draw to the last by an addition's latency, which a batch's draws,
// a few cycles each, would wait on.
volatile uint32_t draw_sink;
uint32_t bits_of(Point2 p) { return std::bit_cast<uint32_t>(p.x) ^ std::bit_cast<uint32_t>(p.y); }

constexpr uint32_t generation_sizes[3] = {4096, 65536, 1u << 20};
constexpr std::array<uint32_t, 3> batch_sizes = {8, 16, 64};

struct Figures {
  double generate[3];  // seconds per sample at the sizes above
  double draw;         // seconds per 2D draw from a prepared pattern, random index
  double setup_draw;   // seconds per pattern setup plus one draw
  std::array<double, batch_sizes.size()> batched;  // seconds per draw, in batches of each size
  size_t table_bytes;
};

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
    uint32_t acc = 0;
    for (uint32_t k = 0; k < draws; ++k) acc ^= bits_of(prepared[k % patterns].sample(indices[k]));
    draw_sink = acc;
  });
  // The same draws, each batch of consecutive indices from one pattern, the results consumed
  // as above.
  for (size_t b = 0; b < batch_sizes.size(); ++b) {
    const uint32_t size = batch_sizes[b];
    f.batched[b] = 1 / best_rate(min_seconds, draws, [&] {
      uint32_t acc = 0;
      for (uint32_t k = 0; k < draws; k += size) {
        prepared[(k / size) % patterns].sample(std::span(indices).subspan(k, size), std::span(out).first(size));
        for (uint32_t m = 0; m < size; ++m) acc ^= bits_of(out[m]);
      }
      draw_sink = acc;
    });
  }
  f.setup_draw = 1 / best_rate(min_seconds, draws, [&] {
    uint32_t acc = 0;
    for (uint32_t k = 0; k < draws; ++k) {
      uint32_t p = k % patterns;
      acc ^= bits_of(seq.pattern(domains[p], dimensions[p]).sample(indices[k]));
    }
    draw_sink = acc;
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
  std::vector<Figures> figures;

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
    const Figures& f = figures.emplace_back(std::visit([&](const auto& s) { return measure(s, seconds); }, seq));
    auto rate = [](double seconds) { return seconds > 0 ? 1e-6 / seconds : 0.0; };
    std::printf("%-12s %9.3g %9.3g %9.3g  %9.1f %6.2f  %9.1f %6.2f  %9.2f\n", name.c_str(),
                rate(f.generate[0]), rate(f.generate[1]), rate(f.generate[2]), 1e-6 / f.draw,
                f.draw / random.draw, 1e-6 / f.setup_draw, f.setup_draw / random.setup_draw,
                double(f.table_bytes) / (1 << 20));
    std::printf("%-12s %9s %9s %9s  %9.2f ns\n", "", "", "", "", 1e9 * f.draw);
  }

  std::printf(
      "\nbatched draws, on %s: the draws above, B at a time from one prepared pattern, by\n"
      "sample(indices, out). x: the rate over draw's.\n\n",
      std::string(batched::target_name(batched::current_target())).c_str());
  std::printf("%-12s %9s", "sequence", "draw");
  for (uint32_t size : batch_sizes) std::printf("  %6s %-2u %6s", "B =", size, "x");
  std::printf("\n%-12s %9s", "", "Mdraw/s");
  for (size_t b = 0; b < batch_sizes.size(); ++b) std::printf("  %9s %6s", "Mdraw/s", "");
  std::printf("\n");
  for (size_t n = 0; n < names.size(); ++n) {
    const Figures& f = figures[n];
    std::printf("%-12s %9.1f", names[n].c_str(), 1e-6 / f.draw);
    for (double batched : f.batched) std::printf("  %9.1f %6.2f", 1e-6 / batched, f.draw / batched);
    std::printf("\n");
  }
}

}  // namespace pmj
