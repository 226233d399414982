#include "samplers/sequence.h"

#include <array>
#include <utility>

namespace pmj {

namespace {

template <size_t... I>
constexpr auto catalogue_of(std::index_sequence<I...>) {
  return std::array<SequenceInfo, sizeof...(I)>{
      SequenceInfo{std::variant_alternative_t<I, Sequence>::name,
                   std::variant_alternative_t<I, Sequence>::summary}...};
}

constexpr auto catalogue = catalogue_of(std::make_index_sequence<std::variant_size_v<Sequence>>());

template <size_t I = 0>
Sequence make_by_index(size_t index, uint64_t seed) {
  if constexpr (I < std::variant_size_v<Sequence>) {
    if (index == I) return Sequence(std::in_place_index<I>, seed);
    return make_by_index<I + 1>(index, seed);
  } else {
    throw std::logic_error("sequence index out of range");
  }
}

}  // namespace

std::span<const SequenceInfo> sequence_catalogue() { return catalogue; }

Sequence make_sequence(std::string_view name, uint64_t seed) {
  for (size_t i = 0; i < catalogue.size(); ++i)
    if (catalogue[i].name == name) return make_by_index(i, seed);
  throw std::invalid_argument("unknown sequence '" + std::string(name) +
                              "' (known: " + sequence_names() + ")");
}

std::string_view sequence_name(const Sequence& sequence) {
  return catalogue[sequence.index()].name;
}

std::string sequence_names() {
  std::string names;
  for (const auto& info : catalogue) {
    if (!names.empty()) names += ", ";
    names += info.name;
  }
  return names;
}

}  // namespace pmj
