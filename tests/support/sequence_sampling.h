// Drawing samples from a type-erased sequence, for tests.
#pragma once

#include <cstdint>
#include <vector>

#include "samplers/sequence.h"

namespace pmj::test {

// `read(pattern, i)` for samples first .. first + count - 1 of pattern (domain, dimension).
template <class T, class Read>
std::vector<T> over_pattern(const Sequence& sequence, uint64_t domain, uint32_t dimension, uint32_t count,
                            uint32_t first, Read read) {
  std::vector<T> out(count);
  std::visit(
      [&](const auto& s) {
        auto pattern = s.pattern(domain, dimension);
        for (uint32_t i = 0; i < count; ++i) out[i] = read(pattern, first + i);
      },
      sequence);
  return out;
}

inline std::vector<Point2> samples(const Sequence& sequence, uint64_t domain, uint32_t dimension,
                                   uint32_t count, uint32_t first = 0) {
  return over_pattern<Point2>(sequence, domain, dimension, count, first,
                              [](const auto& p, uint32_t i) { return p.sample(i); });
}

inline std::vector<int> classes(const Sequence& sequence, uint64_t domain, uint32_t dimension,
                                uint32_t count, uint32_t first = 0) {
  return over_pattern<int>(sequence, domain, dimension, count, first,
                           [](const auto& p, uint32_t i) { return p.sample_class(i); });
}

// The names of all registered sequences, for parameterised tests.
inline std::vector<std::string> all_sequence_names() {
  std::vector<std::string> names;
  for (const auto& info : sequence_catalogue()) names.emplace_back(info.name);
  return names;
}

}  // namespace pmj::test
