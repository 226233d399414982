// Which dimensions a sample draws, how its patterns pair, and how pixels' first samples
// relate across the screen: everything but the sequence that decides a render's samples.
#pragma once

#include <optional>
#include <string_view>

#include "sampling/pairing.h"
#include "sampling/screen_space.h"

namespace pmj {

// How a sample picks its position in the pixel: drawn from the pixel dimension (the box
// filter's pixel integral), or always the centre, so that only the other dimensions vary
// (the seed's area-light experiments).
enum class PixelSampling { box, centre };

inline std::string_view pixel_sampling_name(PixelSampling pixel) {
  switch (pixel) {
    case PixelSampling::box: return "box";
    case PixelSampling::centre: return "centre";
  }
  return {};
}

inline std::optional<PixelSampling> parse_pixel_sampling(std::string_view name) {
  for (PixelSampling p : {PixelSampling::box, PixelSampling::centre})
    if (pixel_sampling_name(p) == name) return p;
  return std::nullopt;
}

struct SampleLayout {
  PixelSampling pixel = PixelSampling::box;
  Pairing pairing = Pairing::shuffled;
  ScreenSpace screen = ScreenSpace::independent;
  bool operator==(const SampleLayout&) const = default;
};

}  // namespace pmj
