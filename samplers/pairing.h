// Combining 2D patterns into one higher-dimensional sample: the pixel position with the lens
// position (4D, depth of field), with the time (3D, motion blur), or all three (5D), and with
// the first bounce's light point and BSDF direction (4D each).
//
//   naive       the pixel, lens and time read their points in the sequence's own order. For a
//               digital sequence that pairs scrambles of the same points, which correlates them.
//   shuffled    each pattern shuffles its own order (Cook's decorrelation).
//   stratified  the pixel reads the points in order and the others read them in fixed orders
//               chosen so that every power-of-two prefix is stratified in 4D, 3D and 5D (the
//               seed's "swap pairs until stratified"). The orders only reorder points within
//               each level [2^k, 2^(k+1)), so each pattern's power-of-two prefixes keep their
//               points, and an Owen scramble or digit xor of each coordinate keeps the strata.
//               The light and BSDF orders are the pixel's partners only when the pixel is drawn.
//
// Patterns not named here (later bounces) are always shuffled.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "digital.h"

namespace pmj {

enum class Pairing { naive, shuffled, stratified };

std::optional<Pairing> parse_pairing(std::string_view name);
std::string_view pairing_name(Pairing pairing);

// The strata a prefix of 2^m points is held to: the grid over `axes` coordinates with m bits
// shared out as evenly as possible, the first axes of the list taking the extra ones. The
// axes are listed (pixel x, lens x, pixel y, lens y) for 4D, (pixel x, time, pixel y) for 3D
// and (pixel x, lens x, time, pixel y, lens y) for 5D, so that each new bit alternates
// between the patterns.
std::vector<int> stratum_bits(int m, int axes);

// The orders for one digital sequence, computed once per process (about 0.08 s).
class StratifiedOrders {
 public:
  static constexpr int log2_size = 12;

  static const StratifiedOrders& get(const DigitalMatrices& matrices);

  // Past the table, each aligned block of 4096 reads the same order: the block is a digital
  // shift of the first, which moves all three patterns' strata alike, so each block is
  // stratified on its own; but the shift maps the first block's cells onto themselves, so
  // a prefix of 8192 holds two points in half of its cells. A table of 2^15 would cure it:
  // the swap search then took 22 s and still left collisions.
  uint32_t lens(uint32_t i) const { return reordered(lens_, i); }
  // The first bounce's light point and BSDF direction, each stratified with the pixel in 4D
  // as the lens is, by orders of their own.
  uint32_t light(uint32_t i) const { return reordered(light_, i); }
  uint32_t bsdf(uint32_t i) const { return reordered(bsdf_, i); }
  // Time stratified with the pixel (3D), or with the pixel and the lens (5D).
  uint32_t time(uint32_t i, bool with_lens) const {
    return reordered(with_lens ? time_with_lens_ : time_, i);
  }

  explicit StratifiedOrders(const DigitalMatrices& matrices);

 private:
  static uint32_t reordered(const std::vector<uint32_t>& order, uint32_t i) {
    constexpr uint32_t mask = (1u << log2_size) - 1;
    return (i & ~mask) | order[i & mask];
  }
  std::vector<uint32_t> lens_, light_, bsdf_, time_, time_with_lens_;
};

}  // namespace pmj
