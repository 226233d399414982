// What happens at the vertices where paths scatter, a vector of paths at a time: the light
// sample's contribution and its shadow ray, then the BSDF direction, the throughput, Russian
// roulette and the ray the path leaves by. Written with Google Highway in scatter.cpp and
// dispatched at run time to the CPU's instruction set; every lane computes,
// operation for operation, what the scalar formulas it stands for give (integrator.h's, with
// path_vertex.h's offsets, warps.h's frame, bsdf.h's BRDF), so the width of the vectors
// changes no bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "samplers/point.h"

namespace pmj {

// One entry per scattering vertex, field by field: the arrays the kernel reads a vector at a
// time. The caller makes room for the vertex count; the kernel reads the first n.
// The most float lanes any x86 target has (AVX-512's 16): the kernels' arrays are padded to
// a multiple, so that the last vector reads and writes inside them.
inline constexpr size_t lane_padding = 64 / sizeof(float);

struct ScatterLanes {
  // The vertex; albedo is the base colour.
  std::vector<glm::vec3> p, ng, facing, shading_normal, albedo, throughput;
  std::vector<float> magnitude;
  // Its BRDF beyond the base colour (render/bsdf.h's SurfaceBsdf, when glossy), and the
  // direction the path arrived from, unit, away from the vertex.
  std::vector<glm::vec3> wo, f0;
  std::vector<float> metallic, alpha, f90, specular_probability;
  // Its light sample (when lights are sampled), as render/lights.h's LightSample gives it;
  // the flags are 0 or -1 (every bit set).
  std::vector<glm::vec3> light_wi, light_position, light_radiance;
  std::vector<float> light_pdf;
  std::vector<int32_t> light_delta, light_infinite;
  // What Lights::sample(lanes, n) reads to make it: the vertex's shutter time and light
  // point, and its own working entries (render/light_lanes.h).
  std::vector<float> time;
  std::vector<Point2> light_point;
  std::vector<int32_t> light_emitter, light_scalar;
  // Its points of the bsdf and choices dimensions (choices.y decides roulette), and, when
  // glossy, its BSDF direction about +z in the shading frame (bsdf.h's sample_bsdf of the
  // bsdf point); where every surface is Lambertian the kernel maps the point itself
  // (warps.h's cosine_hemisphere).
  std::vector<Point2> bsdf_point, choices;
  std::vector<glm::vec3> local_direction;

  // What becomes of it: a shadow ray and what it adds if unblocked (cast[k] != 0), ...
  std::vector<glm::vec3> shadow_origin, shadow_direction, contribution;
  std::vector<float> shadow_t_max;
  std::vector<int32_t> casts_shadow;
  // ... and the path's next ray, throughput and direction density (goes_on[k] != 0).
  std::vector<glm::vec3> next_origin, next_direction, next_throughput;
  std::vector<float> next_bsdf_pdf;
  std::vector<int32_t> goes_on;

  // Every array holds n entries at least, and a whole vector past them. They never shrink,
  // so that a batch after a smaller one does not zero them again.
  void make_room(size_t n);
};

struct ScatterSettings {
  bool glossy;          // the metallic-roughness BRDF (bsdf.h); else every vertex is Lambertian
  bool samples_lights;  // a light sample per vertex, in the light_* fields
  bool mis_weights;     // weigh it by the power heuristic (else it takes the full weight)
  bool samples_bsdf;    // sample a direction to go on in
  bool roulette;        // and let Russian roulette decide
};

// Fills the outputs of lanes[0, n). It runs on the instruction set the batched draws do:
// batched::use_target (samplers/batched_draws.h) pins both.
void scatter(const ScatterSettings& settings, ScatterLanes& lanes, size_t n);

}  // namespace pmj
