// Adding renders of disjoint sample ranges of one image into one render. The sums are exact
// (film/exact_sum.h), so the result holds the bits one render of the union would, whatever
// the split and the order of the inputs.
#pragma once

#include <string>
#include <vector>

#include "film/exr_file.h"

namespace pmj {

struct NamedRender {
  std::string path;  // for messages
  RenderFile render;
};

// Throws std::runtime_error naming the file and the field when the inputs are not renders
// of one image by one method: a different scene (by content), sequence, seed, pixel
// sampling, pairing, screen space, size, camera, shutter, intersection, path settings or
// class split; an adaptive render; or sample ranges that overlap. Gaps between ranges are
// allowed: the result holds the samples of its ranges, and its spp is their count.
RenderFile merge_renders(const std::vector<NamedRender>& inputs);

}  // namespace pmj
