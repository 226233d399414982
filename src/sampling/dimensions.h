// The fixed layout of sample dimensions. Every dimension pair is its own pattern of the
// chosen sequence (see samplers/sequence.h), so a dimension that is not drawn (the lens of
// a pinhole camera, bounces past the end of a path) shifts nothing else.
//
// Every rule about dimensions (this layout, how each pairs with the pixel, which one splits
// the classes) is a switch over Dimension without a default, and the build turns a missed
// case into an error (-Werror=switch): a new dimension does not compile until each rule
// covers it.
#pragma once

#include <cstdint>

namespace pmj {

enum class Dimension : uint8_t {
  pixel,    // position in the pixel (box filter)
  lens,     // point on the lens (thin-lens depth of field)
  time,     // x: time in the shutter interval; y: unused
  light,    // per bounce: point on the light
  bsdf,     // per bounce: BSDF direction
  choices,  // per bounce: x: emissive mesh, y: roulette
};

// The pattern a dimension reads; `bounce` (0 at the first surface hit) counts only for the
// three that every bounce draws anew.
constexpr uint32_t pair_index(Dimension dimension, uint32_t bounce = 0) {
  switch (dimension) {
    case Dimension::pixel: return 0;
    case Dimension::lens: return 1;
    case Dimension::time: return 2;
    case Dimension::light: return 3 + 3 * bounce;
    case Dimension::bsdf: return 4 + 3 * bounce;
    case Dimension::choices: return 5 + 3 * bounce;
  }
  return 0;  // not reached: every case returns
}

// The patterns a path of `bounces` bounces can read.
constexpr uint32_t pair_count(uint32_t bounces) { return 3 + 3 * bounces; }

}  // namespace pmj
