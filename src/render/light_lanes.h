// Light samples on emissive triangles, a vector of vertices at a time: the part of
// Lights::sample (render/lights.h) that most vertices of a scene lit by area lights take,
// a point uniform by area on a triangle that neither moves nor has an emission texture or
// cut-out, seen from far enough off that its solid angle's bound rules out sampling it by
// solid angle. Written with Google Highway, dispatched at run time like the scatter kernel
// (render/scatter.h); every lane computes, operation for operation, what the scalar
// Lights::sample gives, so a vertex's light sample does not depend on the vertices beside it
// nor on the instruction set. The lanes it cannot take it marks for the scalar code.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/scatter.h"

namespace pmj {

// What the kernel reads of each emitter, flat, so that a vector of lanes gathers its fields.
struct EmitterTable {
  // Per emitter, float_fields floats (its triangle as a corner and two edges, its unit normal,
  // area, the probability of choosing it, its emission) and double_fields doubles (the
  // centroid and radius of the sphere about its corners that bounds its solid angle).
  enum Float : int32_t { p0, edge1 = 3, edge2 = 6, normal = 9, area = 12, probability, emission, float_fields = 17 };
  enum Double : int32_t { centroid, radius = 3, double_fields };
  std::vector<float> floats;
  std::vector<double> doubles;
  // The two choices (Lights' own tables): the sources' cumulative power, and for each source
  // its emitters [first, end), or, where it is no mesh the kernel takes, first = end = -1;
  // the emitters' cumulative power within each mesh, and whether the kernel takes each (-1)
  // or leaves it to the scalar code (0).
  std::vector<double> source_cdf, emitter_cdf;
  std::vector<int32_t> source_first, source_end, taken;
};

// For each lane k < n, the choice Lights::sample makes of a source and an emitter from
// lanes.choices[k].x and lanes.light_point[k].x; where it is an emitter the kernel takes
// (lanes.light_emitter[k] is set to it, else to -1), the point's x is rescaled within its
// mesh as Lights::sample does and the light sample from lanes.p[k] written into the light_*
// fields. lanes.light_scalar[k] is set (-1) where the scalar code is to make the sample (the
// emitter is -1 or its triangle is sampled by solid angle), 0 where the kernel's stands.
void sample_emitters(const EmitterTable& table, ScatterLanes& lanes, size_t n);

}  // namespace pmj
