// The sequence module's public face: every registered sequence, chosen by name at run time.
//
// A sequence is a small value type with
//   static constexpr std::string_view name, summary;
//   explicit S(uint64_t seed);
//   S::Pattern pattern(uint64_t domain, uint32_t dimension) const;
// and a Pattern with
//   Point2 sample(uint32_t index) const;      // any index, in any order: random access
//   void sample(std::span<const uint32_t> indices, std::span<Point2> out) const;
//                                             // the same at many indices, bit for bit, and
//                                             // vectorised where it pays (batched_draws.h)
//   int sample_class(uint32_t index) const;   // 0 (class A) or 1 (class B), O(1)
// A domain is what the renderer calls a pixel and `integrate` a trial; a dimension is a 2D
// dimension pair within it. Different (domain, dimension) give decorrelated patterns.
//
// Hot loops dispatch once with std::visit and run on the concrete type.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

#include "samplers/digital.h"
#include "samplers/halton.h"
#include "samplers/progressive_jittered.h"
#include "samplers/random.h"

namespace pmj {

using Sequence = std::variant<RandomSequence, HaltonRotSequence, HaltonOwenSequence,
                              SobolRotSequence, SobolXorSequence, SobolOwenSequence, PjSequence,
                              PmjSequence, Pmj02Sequence, PjbnSequence, PmjbnSequence,
                              Pmj02bnSequence>;

struct SequenceInfo {
  std::string_view name;
  std::string_view summary;
};

// Every registered sequence, in a fixed order.
std::span<const SequenceInfo> sequence_catalogue();

// Throws std::invalid_argument naming the known sequences when `name` is not one.
Sequence make_sequence(std::string_view name, uint64_t seed);

std::string_view sequence_name(const Sequence& sequence);

// "random, halton-rot, ..." for messages and help texts.
std::string sequence_names();

}  // namespace pmj
