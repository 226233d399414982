// Timing for the benchmark commands.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>

namespace pmj {

// Units of work per second of `run`, which does `units` per call: the best of three
// timings, each calling it until `min_seconds` have passed. The best timing is the one
// least disturbed by other jobs on a shared machine.
template <class Run>
double best_rate(double min_seconds, double units, Run run) {
  using clock = std::chrono::steady_clock;
  double best = 0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    auto start = clock::now();
    uint64_t calls = 0;
    double elapsed;
    do {
      run();
      ++calls;
      elapsed = std::chrono::duration<double>(clock::now() - start).count();
    } while (elapsed < min_seconds);
    best = std::max(best, double(calls) * units / elapsed);
  }
  return best;
}

}  // namespace pmj
