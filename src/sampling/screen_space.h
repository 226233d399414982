// How pixels' first samples relate across the screen, and the blue-noise mask that one of the
// ways uses.
//
//   independent  each pixel's patterns are its own (the default).
//   blocks       the first samples of the 16 pixels of each 4x4 block are the first 16 points
//                of one pattern of the block, so together they are stratified (the seed's
//                "fully stratify the first sample in 4x4 pixel blocks").
//   blue-noise   the first samples follow a blue-noise mask (below), so that their errors are
//                blue noise across the screen.
// Either way a pixel keeps its own progressive sequence: its patterns are shifted by a digit
// xor that takes their first point to the chosen one. A digit xor keeps every elementary
// interval, and with a uniform first point every sample stays uniform, so each pixel's
// estimate keeps its stratification and stays unbiased.
//
// A blue-noise dither mask: a 64x64 tile holding every rank 0..4095 once, arranged by
// Ulichney's void-and-cluster method so that the pixels of any range of ranks are spread as
// blue noise over the (tiled) screen, and so that the ranks of nearby pixels differ a lot.
//
// The renderer uses it to place each pixel's first sample of a dimension pair: coordinate x
// at (rank + 1/2) / 4096 of the mask read at one offset, y at another, both rotated by a
// random amount per seed. The first samples' errors are then blue noise across the screen in
// each coordinate (Georgiev and Fajardo 2016 use one mask per dimension the same way).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace pmj {

enum class ScreenSpace { independent, blocks, blue_noise };
inline constexpr std::array all_screen_spaces{ScreenSpace::independent, ScreenSpace::blocks, ScreenSpace::blue_noise};

std::optional<ScreenSpace> parse_screen_space(std::string_view name);
std::string_view screen_space_name(ScreenSpace screen);

class BlueNoiseMask {
 public:
  static constexpr int log2_size = 6;
  static constexpr uint32_t size = 1u << log2_size;  // pixels per side
  static constexpr uint32_t ranks = size * size;

  // Built on first use (about 0.1 s), the same in every process.
  static const BlueNoiseMask& get();

  // The rank of pixel (x, y) of the tiled plane.
  uint32_t rank(uint32_t x, uint32_t y) const { return ranks_[(y & (size - 1)) * size + (x & (size - 1))]; }

  BlueNoiseMask();

 private:
  std::vector<uint32_t> ranks_;
};

}  // namespace pmj
