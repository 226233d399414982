// The film as a multi-layer OpenEXR file, written atomically: the file is written beside
// the target under a temporary name and renamed over it, so a reader (or an interrupted
// render) never sees a partial image.
//
// Layers: R, G, B (the pixel mean), A.R/G/B and B.R/G/B (the class means), spp. The exact
// accumulator state rides along as 32-bit integer channels: state.{A,B}.{R,G,B}.w0..w3 (the
// four words of each class's exact sum, film/exact_sum.h, least significant first),
// state.{A,B}.count, state.squares.{R,G,B}.w0..w3 (the sum of squares) and state.next (each
// pixel's next sample index), so that a render resumed from the file continues bit for bit
// and renders of disjoint sample ranges merge exactly.
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "film/film.h"
#include "film/metadata.h"
#include "film/pixel_estimates.h"

namespace pmj {


// With `error` (one value per pixel, row-major) the file gains the layer `error`: adaptive
// sampling's estimate.
void write_exr(const std::string& path, const Film& film, const RenderMetadata& metadata,
               std::span<const float> error = {});

struct RenderFile {
  Film film;
  RenderMetadata metadata;
  std::vector<float> error;  // the layer `error`, where the file has it (adaptive renders)
};

// The film and the metadata of a file written by write_exr; throws std::runtime_error
// naming the file and what is missing.
RenderFile read_exr_state(const std::string& path);

// A reference image, kept small: R, G, B in half floats; variance.R/G/B (of each value) and
// sample_variance.R/G/B (of one sample; see pixel_estimates.h) in 32-bit floats; and spp.
void write_reference_exr(const std::string& path, const PixelEstimates& image, const RenderMetadata& metadata);

// The estimates of a render's EXR (from its exact state) or of a reference EXR. A half
// float value carries its own rounding in its variance: an ulp of 2^-10 relative, uniform.
PixelEstimates read_pixel_estimates(const std::string& path);

// Float planes under the given channel names, e.g. an error image; `planes[k]` is row-major.
void write_float_exr(const std::string& path, int width, int height, const std::vector<std::string>& names,
                     const std::vector<std::vector<float>>& planes);

}  // namespace pmj
