// `pmjtrace bench`: every sequence's single-thread generation and random-access draw rates,
// against `random`'s, then its batched draws' rates against its own draws', printed as tables.
#pragma once

#include <string>
#include <vector>

namespace pmj {

// `sequences` empty: all of them. `seconds`: the least time per measurement.
void run_sequence_bench(const std::vector<std::string>& sequences, double seconds);

}  // namespace pmj
