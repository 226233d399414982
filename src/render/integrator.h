// A unidirectional path tracer for Lambertian surfaces and one-sided Lambertian area
// lights: next-event estimation and BSDF sampling, combined by multiple importance
// sampling with the power heuristic (light sampling alone at the last vertex), and Russian
// roulette past a configurable depth.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/glm.hpp>

#include "render/lights.h"
#include "render/path_vertex.h"
#include "render/ray_tracer.h"
#include "render/scene.h"
#include "render/warps.h"
#include "sampling/dimensions.h"

namespace pmj {

enum class LightStrategy { mis, light_only, bsdf_only };

struct PathSettings {
  int max_segments = 5;      // camera ray included: 1 sees emitters only
  int roulette_segments = 3; // roulette decides after this many segments; 0: never
  LightStrategy strategy = LightStrategy::mis;
};

struct SceneView {
  const Scene& scene;
  const RayTracer& tracer;
  const Lights& lights;
};

inline float power_heuristic(float a, float b) { return a * a / (a * a + b * b); }

// Radiance arriving at `origin` from `direction` (unit) at normalised shutter time `time`.
// `samples.get(dimension, bounce)` returns the current sample's point of that dimension.
template <class Samples>
glm::vec3 trace_path(const SceneView& view, glm::vec3 origin, glm::vec3 direction, Samples& samples,
                     const PathSettings& settings, float time = 0.0f) {
  constexpr float inv_pi = std::numbers::inv_pi_v<float>;
  glm::vec3 radiance(0.0f), throughput(1.0f);
  float bsdf_pdf = 0.0f;  // solid-angle density of the direction just sampled
  glm::vec3 previous(0.0f);  // the vertex it was sampled at, where light sampling looked from
  for (int segments = 1;; ++segments) {
    Hit hit;
    if (!view.tracer.intersect(origin, direction, hit, std::numeric_limits<float>::infinity(), time)) break;
    const Mesh& mesh = view.scene.meshes[hit.mesh];
    const Material& material = view.scene.materials[mesh.material];
    const PathVertex vertex = path_vertex(mesh, hit, direction, time);
    const glm::uvec3 tri = vertex.triangle;
    const glm::vec3 p = vertex.p;

    if (material.emissive() && vertex.cos_out > 0) {
      float weight = 1.0f;
      if (segments > 1 && settings.strategy == LightStrategy::light_only) weight = 0.0f;
      if (segments > 1 && settings.strategy == LightStrategy::mis) {
        float light_pdf =
            view.lights.pdf_area(hit.mesh, hit.triangle, previous, p, time) * hit.t * hit.t / vertex.cos_out;
        weight = power_heuristic(bsdf_pdf, light_pdf);
      }
      radiance += weight * throughput *
                  surface_colour(view.scene, mesh, tri, hit.u, hit.v, material.emission, material.emission_texture);
    }
    if (segments >= settings.max_segments) break;
    glm::vec3 albedo = surface_colour(view.scene, mesh, tri, hit.u, hit.v, material.albedo, material.albedo_texture);
    if (!reflects(albedo)) break;

    // The shading frame faces the incoming ray, as the vertex's facing normal does.
    const glm::vec3 facing = vertex.facing;
    glm::vec3 ns = facing;
    if (!mesh.normals.empty()) {
      glm::vec3 n = (1 - hit.u - hit.v) * mesh.normal(tri.x, time) + hit.u * mesh.normal(tri.y, time) +
                    hit.v * mesh.normal(tri.z, time);
      if (glm::dot(n, n) > 0) ns = glm::normalize(glm::dot(n, facing) < 0 ? -n : n);
    }
    const uint32_t bounce = uint32_t(segments - 1);
    Point2 choices = samples.get(Dimension::choices, bounce);
    glm::vec3 reflectance = albedo * inv_pi;

    // At the last vertex a BSDF direction could only find an emitter, which light sampling
    // finds alone, by solid angle nearly in proportion to the integrand: there the light
    // sample takes the full weight and the path ends, one closest-hit ray short.
    const bool samples_lights = settings.strategy != LightStrategy::bsdf_only && !view.lights.empty();
    const bool last = segments + 1 == settings.max_segments;
    if (samples_lights) {
      LightSample light = view.lights.sample(choices.x, samples.get(Dimension::light, bounce), p, time);
      glm::vec3 to_light = light.position - p;
      float distance2 = glm::dot(to_light, to_light);
      glm::vec3 wi = to_light / std::sqrt(distance2);
      float cos_light = -glm::dot(light.normal, wi), cos_surface = glm::dot(ns, wi);
      if (cos_light > 0 && cos_surface > 0 && glm::dot(wi, facing) > 0) {
        const ShadowRay shadow = shadow_ray(vertex, wi, light.position);
        if (!view.tracer.occluded(shadow.origin, shadow.direction, shadow.t_max, time)) {
          float light_pdf = light.pdf_area * distance2 / cos_light;
          float weight = settings.strategy == LightStrategy::mis && !last
                             ? power_heuristic(light_pdf, cos_surface * inv_pi)
                             : 1.0f;
          radiance += weight * throughput * reflectance * cos_surface * light.radiance / light_pdf;
        }
      }
    }

    if (last && samples_lights) break;

    glm::vec3 wi = Frame(ns).to_world(cosine_hemisphere(samples.get(Dimension::bsdf, bounce)));
    float cos_surface = glm::dot(ns, wi);
    if (glm::dot(wi, facing) <= 0 || cos_surface <= 0) break;  // below the true surface
    throughput *= albedo;  // f cos / pdf for a cosine-distributed direction
    bsdf_pdf = cos_surface * inv_pi;
    if (settings.roulette_segments > 0 && segments >= settings.roulette_segments) {
      float survive = std::min(1.0f, std::max({throughput.x, throughput.y, throughput.z}));
      survive = std::max(survive, 0.05f);
      if (choices.y >= survive) break;
      throughput /= survive;
    }
    previous = p;
    origin = leaving(vertex, wi);
    direction = wi;
  }
  return radiance;
}

}  // namespace pmj
