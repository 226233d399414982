#include "sampling/screen_space.h"

#include <algorithm>
#include <cmath>

#include "samplers/hash.h"

namespace pmj {

std::optional<ScreenSpace> parse_screen_space(std::string_view name) {
  for (ScreenSpace s : all_screen_spaces)
    if (screen_space_name(s) == name) return s;
  return std::nullopt;
}

std::string_view screen_space_name(ScreenSpace screen) {
  switch (screen) {
    case ScreenSpace::independent:
      return "independent";
    case ScreenSpace::blocks:
      return "blocks";
    case ScreenSpace::blue_noise:
      return "blue-noise";
  }
  return {};
}

namespace {

constexpr uint32_t n = BlueNoiseMask::ranks;
constexpr int side = int(BlueNoiseMask::size);

// The energy of a set of pixels at every pixel: a Gaussian (sigma 1.5, Ulichney's choice) of
// the toroidal distance to each member, kept up to date as members come and go.
class Energy {
 public:
  Energy() : kernel_(n), energy_(n, 0.0) {
    for (int dy = 0; dy < side; ++dy)
      for (int dx = 0; dx < side; ++dx) {
        int tx = std::min(dx, side - dx), ty = std::min(dy, side - dy);
        kernel_[size_t(dy * side + dx)] = std::exp(-(tx * tx + ty * ty) / (2 * 1.5 * 1.5));
      }
  }
  void change(uint32_t pixel, double sign) {
    int px = int(pixel) % side, py = int(pixel) / side;
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        energy_[size_t(y * side + x)] +=
            sign * kernel_[size_t(((y - py + side) % side) * side + (x - px + side) % side)];
  }
  // The member with the most energy (the tightest cluster) or the non-member with the least
  // (the largest void).
  uint32_t extreme(const std::vector<bool>& member, bool among_members) const {
    uint32_t best = n;
    for (uint32_t p = 0; p < n; ++p) {
      if (member[p] != among_members) continue;
      if (best == n || (among_members ? energy_[p] > energy_[best] : energy_[p] < energy_[best])) best = p;
    }
    return best;
  }

 private:
  std::vector<double> kernel_, energy_;
};

}  // namespace

BlueNoiseMask::BlueNoiseMask() : ranks_(n) {
  // An initial pattern of a tenth of the pixels, at random, relaxed by moving the tightest
  // cluster's pixel to the largest void until that would undo itself (with a bound, in case
  // it cycles).
  std::vector<bool> member(n, false);
  Energy energy;
  SplitMix64 rng(0x766f6964);
  uint32_t initial = 0;
  while (initial < n / 10) {
    uint32_t p = rng.below(n);
    if (member[p]) continue;
    member[p] = true, energy.change(p, +1), ++initial;
  }
  for (uint32_t moves = 0; moves < n; ++moves) {
    uint32_t cluster = energy.extreme(member, true);
    member[cluster] = false, energy.change(cluster, -1);
    uint32_t void_ = energy.extreme(member, false);
    member[void_] = true, energy.change(void_, +1);
    if (void_ == cluster) break;
  }
  // Ranks below the initial count: take clusters away from a copy, the tightest last ranked.
  {
    std::vector<bool> left = member;
    Energy e = energy;
    for (uint32_t r = initial; r-- > 0;) {
      uint32_t cluster = e.extreme(left, true);
      left[cluster] = false, e.change(cluster, -1);
      ranks_[cluster] = r;
    }
  }
  // The rest: fill the largest void, rank by rank.
  for (uint32_t r = initial; r < n; ++r) {
    uint32_t void_ = energy.extreme(member, false);
    member[void_] = true, energy.change(void_, +1);
    ranks_[void_] = r;
  }
}

const BlueNoiseMask& BlueNoiseMask::get() {
  static const BlueNoiseMask mask;
  return mask;
}

}  // namespace pmj
