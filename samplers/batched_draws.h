// The vectorised kernels behind the patterns' batched draws,
//   void sample(std::span<const uint32_t> indices, std::span<Point2> out) const;
// written with Google Highway in batched_draws.cpp and dispatched at run time to the best
// instruction set the CPU has (AVX-512, AVX2, SSE4, SSSE3, or one lane of plain C++), so
// that one binary runs well on any x86-64 machine. Each kernel gives, bit for bit, what the
// pattern's sample(i) gives at every index: the same integer operations, lane by lane, and
// the same exact conversion to float. Highway stays behind this header.
//
// The patterns call these; out.size() must be indices.size(), of any length.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "samplers/point.h"

namespace pmj {

class DigitalMatrices;

namespace batched {

// What a digital pattern's draw needs (digital.h).
struct DigitalDraw {
  const DigitalMatrices* matrices;
  uint32_t index_seed, x_seed, y_seed;
  bool ordered;
};
// One per randomisation of the point values: rotation, digit xor, Owen scrambling.
void digital_rotation(const DigitalDraw& draw, std::span<const uint32_t> indices, std::span<Point2> out);
void digital_xor(const DigitalDraw& draw, std::span<const uint32_t> indices, std::span<Point2> out);
void digital_owen(const DigitalDraw& draw, std::span<const uint32_t> indices, std::span<Point2> out);

// What a pj or pmj pattern's first table needs (progressive_jittered.h). The kernel reads
// every index as one of that table's (its low log2_size bits): the pattern redraws those
// past the table.
struct JitteredDraw {
  const std::array<uint32_t, 2>* table;
  uint32_t log2_size, shuffle_seed, x_seed, y_seed;  // shuffle_seed 0: read in order
};
void jittered_owen(const JitteredDraw& draw, std::span<const uint32_t> indices, std::span<Point2> out);

// A random pattern (random.h): the hash of its key and each index.
void random_hash(uint64_t key, std::span<const uint32_t> indices, std::span<Point2> out);

// The instruction sets the kernels were compiled for that this CPU runs (Highway's target
// bits, best first), and a way to pin the kernels to one of them (0: the best again), so
// that the tests can compare them all. targets() lists only the pinned one while pinned.
std::vector<int64_t> targets();
void use_target(int64_t target);
// The one the kernels run on now, and its name ("AVX2").
int64_t current_target();
std::string_view target_name(int64_t target);

}  // namespace batched
}  // namespace pmj
