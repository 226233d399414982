#include "sampling/sequence_traits.h"

#include <utility>

namespace pmj {

namespace {

template <size_t... I>
constexpr bool every_sequence_described(std::index_sequence<I...>) {
  return (DescribedSequence<std::variant_alternative_t<I, Sequence>> && ...);
}
static_assert(every_sequence_described(std::make_index_sequence<std::variant_size_v<Sequence>>()),
              "every sequence of the Sequence variant states keeps_dyadic_intervals");

template <class Supports>
std::string names_where(Supports supports) {
  std::string names;
  for (const auto& info : sequence_catalogue())
    if (supports(make_sequence(info.name, 1))) names += (names.empty() ? "" : ", ") + std::string(info.name);
  return names;
}

}  // namespace

std::string sequences_supporting(Pairing pairing) {
  return names_where([&](const Sequence& s) { return supports_pairing(s, pairing); });
}

std::string sequences_supporting(ScreenSpace screen) {
  return names_where([&](const Sequence& s) { return supports_screen_space(s, screen); });
}

}  // namespace pmj
