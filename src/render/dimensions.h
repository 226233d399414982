// The fixed layout of sample dimensions. Every dimension pair is its own pattern of the
// chosen sequence (see samplers/sequence.h), so a dimension that is not drawn (the lens of
// a pinhole camera, bounces past the end of a path) shifts nothing else.
#pragma once

#include <cstdint>

namespace pmj::dimensions {

constexpr uint32_t pixel = 0;  // position in the pixel (box filter)
constexpr uint32_t lens = 1;   // point on the lens (thin-lens depth of field)
constexpr uint32_t time = 2;   // x: time in the shutter interval; y: unused
// Bounce b (0 at the first surface hit) draws three pairs.
constexpr uint32_t light(uint32_t bounce) { return 3 + 3 * bounce; }    // point on the light
constexpr uint32_t bsdf(uint32_t bounce) { return 4 + 3 * bounce; }     // BSDF direction
constexpr uint32_t choices(uint32_t bounce) { return 5 + 3 * bounce; }  // x: emissive mesh, y: roulette
constexpr uint32_t count(uint32_t bounces) { return 3 + 3 * bounces; }

}  // namespace pmj::dimensions
