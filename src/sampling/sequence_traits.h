// Which pairings and screen-space modes each sequence supports, from two facts every
// sequence type states about itself:
//   static constexpr bool keeps_dyadic_intervals;  // its randomisation keeps base-2 strata
//   Pattern ordered_pattern(domain, dimension);    // optional: its points in its own order
// A sequence added to the Sequence variant without the first does not compile.
#pragma once

#include <concepts>
#include <string>
#include <variant>

#include "samplers/sequence.h"
#include "sampling/pairing.h"
#include "sampling/screen_space.h"

namespace pmj {

template <class S>
concept DescribedSequence = requires {
  { S::keeps_dyadic_intervals } -> std::convertible_to<bool>;
};

// Sequences that can read their points in their own order, and so be paired other than
// shuffled (pairing.h).
template <class S>
concept OrderedSequence = requires(const S& s) { s.ordered_pattern(0, 0); };

template <class S>
constexpr bool supports_pairing(Pairing pairing) {
  static_assert(DescribedSequence<S>, "a sequence states keeps_dyadic_intervals");
  switch (pairing) {
    case Pairing::shuffled: return true;
    case Pairing::naive: return OrderedSequence<S>;
    // The maps' strata are dyadic intervals of the unrandomised points.
    case Pairing::stratified: return OrderedSequence<S> && S::keeps_dyadic_intervals;
  }
  return false;
}

template <class S>
constexpr bool supports_screen_space(ScreenSpace screen) {
  static_assert(DescribedSequence<S>, "a sequence states keeps_dyadic_intervals");
  switch (screen) {
    case ScreenSpace::independent: return true;
    // Both shift a pixel's patterns by a digit xor, which keeps only dyadic strata.
    case ScreenSpace::blocks:
    case ScreenSpace::blue_noise: return S::keeps_dyadic_intervals;
  }
  return false;
}

inline bool supports_pairing(const Sequence& sequence, Pairing pairing) {
  return std::visit([&](const auto& s) { return supports_pairing<std::decay_t<decltype(s)>>(pairing); }, sequence);
}

inline bool supports_screen_space(const Sequence& sequence, ScreenSpace screen) {
  return std::visit([&](const auto& s) { return supports_screen_space<std::decay_t<decltype(s)>>(screen); },
                    sequence);
}

// What the command line uses unless told: stratified where the sequence supports it.
inline Pairing default_pairing(const Sequence& sequence) {
  return supports_pairing(sequence, Pairing::stratified) ? Pairing::stratified : Pairing::shuffled;
}

// "sobol-xor, sobol-owen, pmj02": the sequences that support the mode, for messages.
std::string sequences_supporting(Pairing pairing);
std::string sequences_supporting(ScreenSpace screen);

}  // namespace pmj
