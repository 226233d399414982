// The vectorised scatter kernel gives, on every instruction set this CPU runs, exactly what
// the scalar formulas it stands for give: the light sample's contribution and shadow ray
// (path_vertex.h's shadow_ray, or one without end toward a light at infinity), the direction
// in the shading frame (warps.h; the Lambertian one mapped from its point in the kernel), the Lambertian or the metallic-roughness BRDF's value,
// density and weight (bsdf.h), roulette and the offset origin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "render/bsdf.h"
#include "render/integrator.h"
#include "render/scatter.h"
#include "samplers/batched_draws.h"
#include "support/lane_checks.h"
#include "samplers/bits.h"
#include "samplers/hash.h"

namespace pmj {
namespace {

using test::expect_bits, test::in_cube, test::uniform;

glm::vec3 unit(SplitMix64& rng) {
  glm::vec3 v;
  do v = in_cube(rng, 2.0f);
  while (glm::dot(v, v) < 1e-4f || glm::dot(v, v) > 1);
  return glm::normalize(v);
}

struct Expected {
  bool casts;
  ShadowRay shadow;
  glm::vec3 contribution;
  bool goes_on;
  glm::vec3 origin, direction, throughput;
  float bsdf_pdf;
};

// The scalar formulas, as the integrator wrote them one path at a time.
Expected scalar_scatter(const ScatterSettings& s, const ScatterLanes& l, size_t k) {
  constexpr float inv_pi = std::numbers::inv_pi_v<float>;
  const PathVertex vertex{{}, l.p[k], l.ng[k], l.facing[k], 0.0f, l.magnitude[k]};
  const glm::vec3 ns = l.shading_normal[k], reflectance = l.albedo[k] * inv_pi;
  const SurfaceBsdf bsdf{l.albedo[k], l.metallic[k], l.alpha[k], l.f0[k], l.f90[k]};
  Expected e{};
  if (s.samples_lights) {
    const glm::vec3 wi = l.light_wi[k];
    const float light_pdf = l.light_pdf[k], cos_surface = glm::dot(ns, wi);
    e.casts = light_pdf > 0 && cos_surface > 0 && glm::dot(wi, vertex.facing) > 0;
    BsdfValue value{reflectance, cos_surface * inv_pi};
    if (s.glossy) {
      const BsdfCosines c = bsdf_cosines(ns, l.wo[k], wi);
      e.casts = e.casts && c.nv > 0;
      value = evaluate_bsdf(bsdf, l.specular_probability[k], c);
    }
    if (e.casts) {
      e.shadow = l.light_infinite[k] ? ShadowRay{leaving(vertex, wi), wi, std::numeric_limits<float>::infinity()}
                                     : shadow_ray(vertex, wi, l.light_position[k]);
      float weight = s.mis_weights && !l.light_delta[k] ? power_heuristic(light_pdf, value.pdf) : 1.0f;
      e.contribution = weight * l.throughput[k] * value.f * cos_surface * l.light_radiance[k] / light_pdf;
    }
  }
  if (!s.samples_bsdf) return e;
  glm::vec3 wi = Frame(ns).to_world(s.glossy ? l.local_direction[k] : cosine_hemisphere(l.bsdf_point[k]));
  float cos_surface = glm::dot(ns, wi);
  if (glm::dot(wi, vertex.facing) <= 0 || cos_surface <= 0) return e;
  glm::vec3 throughput = l.throughput[k] * l.albedo[k];
  float pdf = cos_surface * inv_pi;
  if (s.glossy) {
    const BsdfCosines c = bsdf_cosines(ns, l.wo[k], wi);
    const BsdfValue value = evaluate_bsdf(bsdf, l.specular_probability[k], c);
    if (!(c.nv > 0 && value.pdf > 0)) return e;
    throughput = l.throughput[k] * (value.f * c.nl / value.pdf);
    pdf = value.pdf;
  }
  if (s.roulette) {
    float survive = std::min(1.0f, std::max({throughput.x, throughput.y, throughput.z}));
    survive = std::max(survive, 0.05f);
    if (l.choices[k].y >= survive) return e;
    throughput /= survive;
  }
  e.goes_on = true;
  e.origin = leaving(vertex, wi), e.direction = wi, e.throughput = throughput, e.bsdf_pdf = pdf;
  return e;
}

// Vertices at all scales, facing every way, lights on either side, throughputs that
// roulette keeps and that it ends.
ScatterLanes random_lanes(SplitMix64& rng, size_t n) {
  ScatterLanes l;
  l.make_room(n);
  for (size_t k = 0; k < n; ++k) {
    const float scale = std::pow(10.0f, float(rng.below(7)) - 3.0f);
    l.p[k] = in_cube(rng, scale);
    l.ng[k] = unit(rng);
    l.facing[k] = rng.below(2) ? l.ng[k] : -l.ng[k];
    l.shading_normal[k] = glm::normalize(l.facing[k] + 0.9f * unit(rng));  // often far from the true normal
    l.magnitude[k] = scale;
    l.albedo[k] = glm::vec3(uniform(rng), uniform(rng), uniform(rng));
    l.throughput[k] = glm::vec3(uniform(rng), uniform(rng), uniform(rng)) * 2.0f;
    // Lights of every kind (area, point, directional or environment) as Lights::sample
    // gives them, some behind the vertex, some with no sample (pdf 0).
    l.light_position[k] = l.p[k] + in_cube(rng, 4 * scale);
    l.light_infinite[k] = rng.below(3) == 0 ? -1 : 0;
    l.light_delta[k] = rng.below(3) == 0 ? -1 : 0;
    l.light_wi[k] = l.light_infinite[k] ? unit(rng) : glm::normalize(l.light_position[k] - l.p[k]);
    l.light_radiance[k] = glm::vec3(uniform(rng), uniform(rng), uniform(rng)) * 10.0f;
    l.light_pdf[k] = rng.below(8) == 0 ? 0.0f : uniform(rng) + 0.01f;
    // Materials from Lambertian to mirror-like metal, seen from either side of the shading
    // normal; their directions from the mixture they sample.
    l.wo[k] = rng.below(5) == 0 ? unit(rng) : glm::normalize(l.shading_normal[k] + unit(rng));
    const float metallic = rng.below(3) == 0 ? 0.0f : uniform(rng), specular = rng.below(4) == 0 ? 0.0f : uniform(rng);
    const SurfaceBsdf bsdf = surface_bsdf(l.albedo[k], metallic, uniform(rng), specular,
                                          glm::vec3(uniform(rng), uniform(rng), uniform(rng)) * 2.0f);
    l.metallic[k] = bsdf.metallic, l.alpha[k] = bsdf.alpha, l.f0[k] = bsdf.f0, l.f90[k] = bsdf.f90;
    const glm::vec3 wo_local = Frame(l.shading_normal[k]).to_local(l.wo[k]);
    l.specular_probability[k] = specular_probability(bsdf, wo_local.z);
    // The concentric map's centre, axes and diagonals among the points.
    constexpr Point2 edge_points[] = {{0.5f, 0.5f}, {0.5f, 0.9f}, {0.1f, 0.5f}, {0.25f, 0.25f}, {0.8f, 0.2f}, {0.0f, 0.0f}};
    l.bsdf_point[k] = rng.below(8) == 0 ? edge_points[rng.below(std::size(edge_points))] : Point2{uniform(rng), uniform(rng)};
    l.local_direction[k] = wo_local.z > 0 ? sample_bsdf(bsdf, l.specular_probability[k], wo_local, l.bsdf_point[k])
                                          : cosine_hemisphere(l.bsdf_point[k]);
    l.choices[k] = {uniform(rng), uniform(rng)};
  }
  return l;
}

TEST(ScatterKernel, MatchesTheScalarFormulasOnEveryInstructionSet) {
  const std::vector<int64_t> targets = batched::targets();
  ASSERT_GE(targets.size(), 2u);  // a vector target and the one-lane fallback at least
  for (int64_t target : targets) {
    batched::use_target(target);
    for (const bool glossy : {false, true})
    for (const ScatterSettings s : {ScatterSettings{glossy, true, true, true, true},
                                    ScatterSettings{glossy, true, false, false, false},
                                    ScatterSettings{glossy, false, false, true, false}}) {
      SplitMix64 rng(uint64_t(target) * 7 + 1);
      const size_t n = 301;  // not a multiple of any vector width
      ScatterLanes l = random_lanes(rng, n);
      scatter(s, l, n);
      size_t casts = 0, goes_on = 0;
      for (size_t k = 0; k < n; ++k) {
        const std::string what = std::string(batched::target_name(target)) + ", vertex " + std::to_string(k);
        const Expected e = scalar_scatter(s, l, k);
        if (s.samples_lights) {
          ASSERT_EQ(bool(l.casts_shadow[k]), e.casts) << what;
          if (e.casts) {
            ++casts;
            expect_bits(l.shadow_origin[k], e.shadow.origin, what);
            expect_bits(l.shadow_direction[k], e.shadow.direction, what);
            EXPECT_EQ(l.shadow_t_max[k], e.shadow.t_max) << what;
            expect_bits(l.contribution[k], e.contribution, what);
          }
        }
        if (s.samples_bsdf) {
          ASSERT_EQ(bool(l.goes_on[k]), e.goes_on) << what;
          if (e.goes_on) {
            ++goes_on;
            expect_bits(l.next_origin[k], e.origin, what);
            expect_bits(l.next_direction[k], e.direction, what);
            expect_bits(l.next_throughput[k], e.throughput, what);
            EXPECT_EQ(l.next_bsdf_pdf[k], e.bsdf_pdf) << what;
          }
        }
      }
      // Both outcomes occur, or the comparison proves little.
      if (s.samples_lights) {
        EXPECT_TRUE(casts > n / 10 && casts < n) << casts;
      }
      if (s.samples_bsdf) {
        EXPECT_TRUE(goes_on > n / 10 && goes_on < n) << goes_on;
      }
    }
  }
  batched::use_target(0);
}

}  // namespace
}  // namespace pmj
