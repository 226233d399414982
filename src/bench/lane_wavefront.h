// bench-render's bare path tracer as a vectorised wavefront: the fastest way we know to cast a
// path's rays through Embree and shade them on this CPU, to say how much of a path's time
// Embree's own calls take when everything around them is lean.
#pragma once

#include <glm/glm.hpp>

#include "render/integrator.h"

namespace pmj {

struct LaneWavefrontFigures {
  double rate = 0;             // paths per second
  double embree_fraction = 0;  // of the time, spent inside Embree's calls
  glm::dvec3 mean{0.0};        // radiance per path
};

// Whether this CPU runs the vectorised code: it is compiled for AVX2 and FMA.
bool lane_wavefront_supported();

// One image's paths: their radiance summed, and its square, per channel.
struct LaneWavefrontImage {
  glm::dvec3 sum{0.0}, sum_squares{0.0};
  double embree_seconds = 0;
};

// One path per pixel of a width x height image, jittered in the pixel, `segments` segments
// with next-event estimation at the vertices between them and no roulette, as the bare
// tracer does. Batches of `batch` paths advance a segment at a time: every closest-hit ray
// of a segment in 8-wide packets, the hits shaded eight at a time, the survivors compacted,
// then every shadow ray. Light points are uniform by area on untextured emitters, which is
// less work than the renderer's solid-angle points. Each seed gives another image.
LaneWavefrontImage render_lane_wavefront(const SceneView& view, int width, int height, int segments, int batch,
                                         uint32_t seed);
// Images of seeds 1, 2, ... rendered for the best of three timings of at least `seconds`.
LaneWavefrontFigures measure_lane_wavefront(const SceneView& view, int width, int height, int segments, int batch,
                                            double seconds);

}  // namespace pmj
