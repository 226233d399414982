// Combining 2D patterns into one higher-dimensional sample: the pixel position with the lens
// position (4D, depth of field), with the time (3D, motion blur), or all three (5D), and with
// the first bounce's light point and BSDF direction (4D each).
//
//   naive       the pixel, lens and time read their points in the sequence's own order. For a
//               digital sequence that pairs scrambles of the same points, which correlates them.
//   shuffled    each pattern shuffles its own order (Cook's decorrelation).
//   stratified  the pixel reads the points in order and the others read them through fixed
//               index maps chosen so that every power-of-two prefix is stratified in 4D, 3D
//               and 5D. Each map is linear over GF(2) and sends every aligned block of 2^k
//               indices onto an aligned block, so each pattern's power-of-two prefixes keep
//               their points, any aligned block is stratified as a prefix of its size is, and
//               an Owen scramble or digit xor of each coordinate keeps the strata. The light
//               and BSDF maps are the pixel's partners only when the pixel is drawn.
//
// Which pattern reads which way is pixel_sampler.h's `reading`; the rest are always shuffled.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "samplers/digital.h"

namespace pmj {

enum class Pairing { naive, shuffled, stratified };
inline constexpr std::array all_pairings{Pairing::naive, Pairing::shuffled, Pairing::stratified};

std::optional<Pairing> parse_pairing(std::string_view name);
std::string_view pairing_name(Pairing pairing);

// The strata a prefix of 2^m points is held to: the grid over `axes` coordinates with m bits
// shared out as evenly as possible, the first axes of the list taking the extra ones. The
// axes are listed (pixel x, lens x, pixel y, lens y) for 4D, (pixel x, time, pixel y) for 3D
// and (pixel x, lens x, time, pixel y, lens y) for 5D, so that each new bit alternates
// between the patterns.
std::vector<int> stratum_bits(int m, int axes);

// An invertible linear map of 32-bit sample indices over GF(2) in which bit k of the image is
// bit k of the index plus a combination of the bits above it: aligned blocks of 2^k indices
// go to aligned blocks of 2^k.
class IndexMap {
 public:
  IndexMap();  // the identity
  // columns[k]: the image of index 1 << k; bit k set, none above it.
  explicit IndexMap(const std::array<uint32_t, 32>& columns);
  uint32_t operator()(uint32_t i) const {
    return bytes_[i & 0xff] ^ bytes_[256 + ((i >> 8) & 0xff)] ^ bytes_[512 + ((i >> 16) & 0xff)] ^
           bytes_[768 + (i >> 24)];
  }

 private:
  std::array<uint32_t, 4 * 256> bytes_{};
};

// The maps for one digital sequence, computed once per process (about 15 ms).
// Pixel index i pairs with point map(i) of the partner's pattern: the pairs form a digital
// net whose matrices are the pattern's and the pattern's times the map's, and the map's
// columns are chosen one at a time, lowest first, so that each prefix of 2^m points has full
// rank on its grid (one point per cell); column m decides only the prefixes from 2^(m+1) on.
// That holds at every power of two up to 2^32, and every aligned block is a digital shift of
// a prefix, so a render that stops between powers of two holds whole stratified blocks.
class StratifiedOrders {
 public:
  static const StratifiedOrders& get(const DigitalMatrices& matrices);

  const IndexMap& lens_map() const { return lens_; }
  // The first bounce's light point and BSDF direction, each stratified with the pixel in 4D
  // as the lens is, by maps of their own.
  const IndexMap& light_map() const { return light_; }
  const IndexMap& bsdf_map() const { return bsdf_; }
  // Time stratified with the pixel (3D), or with the pixel and the lens (5D).
  const IndexMap& time_map(bool with_lens) const { return with_lens ? time_with_lens_ : time_; }

  explicit StratifiedOrders(const DigitalMatrices& matrices);

 private:
  IndexMap lens_, light_, bsdf_, time_, time_with_lens_;
};

}  // namespace pmj
