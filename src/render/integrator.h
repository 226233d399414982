// A unidirectional path tracer for glTF's metallic-roughness surfaces (render/bsdf.h; the
// Lambertian ones on a faster path of their own) lit by one-sided Lambertian area lights,
// punctual lights and an environment: next-event estimation and BSDF sampling, combined by
// multiple importance sampling with the power heuristic (light sampling alone at a Lambertian
// scene's last vertex; punctual lights, which no direction finds, by light sampling alone),
// and Russian roulette past a configurable depth.
//
// Paths advance as a wavefront, one segment at a time: the rays of every live path are traced
// together in Embree's packets, the hits are shaded, their shadow rays traced together, and
// the paths that go on are compacted for the next segment. Each path's arithmetic is its own,
// so its value does not depend on the paths traced beside it.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "render/bsdf.h"
#include "render/hit_lanes.h"
#include "render/lights.h"
#include "render/path_vertex.h"
#include "render/ray_tracer.h"
#include "render/scatter.h"
#include "render/scene.h"
#include "render/shading_normal.h"
#include "render/warps.h"
#include "sampling/dimensions.h"

namespace pmj {

enum class LightStrategy { mis, light_only, bsdf_only };

struct PathSettings {
  int max_segments = 5;      // camera ray included: 1 sees emitters only
  int roulette_segments = 3; // roulette decides after this many segments; 0: never
  LightStrategy strategy = LightStrategy::mis;
  // BSDF directions from the lobe mixture, the specular one by its visible normals; or,
  // false, every direction from the cosine: what `compare` measures VNDF sampling's gain
  // against.
  bool visible_normals = true;
};

struct SceneView {
  const Scene& scene;
  const RayTracer& tracer;
  const Lights& lights;
};

inline float power_heuristic(float a, float b) { return a * a / (a * a + b * b); }

// Where a path starts: its camera ray, at normalised shutter time `time`.
struct PathStart {
  glm::vec3 origin, direction;  // direction unit
  float time;
};

// What a batch of paths draws its random decisions from: for each path of the batch named in
// `paths` (ascending), its sample's point of `dimension` at `bounce`.
template <class S>
concept PathSamples = requires(S& s, Dimension d, uint32_t bounce, std::span<const uint32_t> paths,
                               std::span<Point2> out) {
  { s.draw(d, bounce, paths, out) };
};

// Where the paths' time goes, when asked: tracing rays, drawing samples, the rest; and the
// rays they trace.
struct PathProfile {
  double embree = 0, sampling = 0, rest = 0;  // seconds
  uint64_t paths = 0, closest_rays = 0, shadow_rays = 0;
  double seconds() const { return embree + sampling + rest; }
  PathProfile& operator+=(const PathProfile& o) {
    embree += o.embree, sampling += o.sampling, rest += o.rest;
    paths += o.paths, closest_rays += o.closest_rays, shadow_rays += o.shadow_rays;
    return *this;
  }
};

// Adds the time since the last lap to one of a profile's buckets; does nothing without one.
class ProfileClock {
 public:
  explicit ProfileClock(PathProfile* profile) : profile_(profile) {
    if (profile_) start_ = std::chrono::steady_clock::now();
  }
  void lap(double PathProfile::*bucket) {
    if (!profile_) return;
    const auto now = std::chrono::steady_clock::now();
    profile_->*bucket += std::chrono::duration<double>(now - start_).count();
    start_ = now;
  }

 private:
  PathProfile* profile_;
  std::chrono::steady_clock::time_point start_;
};

// The working storage of trace_paths, kept from batch to batch so that a batch allocates
// nothing once the buffers have grown to the batch size.
class PathBuffers {
 public:
  PathProfile* profile = nullptr;  // where trace_paths adds its times and rays, if anywhere

 private:
  template <PathSamples Samples>
  friend void trace_paths(const SceneView&, const PathSettings&, std::span<const PathStart>, Samples&,
                          std::span<glm::vec3>, PathBuffers&);

  struct Path {
    glm::vec3 origin, direction, throughput, radiance;
    glm::vec3 previous;  // the vertex the direction was sampled at, where light sampling looked from
    float bsdf_pdf;      // solid-angle density of the direction
    float time;
  };
  struct Shadowed {
    uint32_t path;
    glm::vec3 contribution;  // added if the shadow ray reaches the light
  };

  std::vector<Path> paths_;
  std::vector<uint32_t> active_, hit_paths_, scattering_paths_, next_;
  std::vector<Ray> rays_;
  std::vector<Hit> hits_;
  HitLanes hit_lanes_;  // the vertices where the rays arrive
  ScatterLanes scattering_;  // the vertices where paths scatter
  std::vector<Ray> shadow_rays_;
  std::vector<uint8_t> blocked_;
  std::vector<Shadowed> shadowed_;
};

// Traces the paths starting at `starts`, writing path k's radiance to radiance[k]. Path k
// draws through `samples` as path k.
template <PathSamples Samples>
void trace_paths(const SceneView& view, const PathSettings& settings, std::span<const PathStart> starts,
                 Samples& samples, std::span<glm::vec3> radiance, PathBuffers& b) {
  const size_t n = starts.size();
  b.paths_.resize(n);
  for (size_t k = 0; k < n; ++k)
    b.paths_[k] = {starts[k].origin, starts[k].direction, glm::vec3(1.0f), glm::vec3(0.0f), glm::vec3(0.0f), 0.0f,
                   starts[k].time};
  b.active_.resize(n);
  std::iota(b.active_.begin(), b.active_.end(), 0u);
  const bool samples_lights = settings.strategy != LightStrategy::bsdf_only && !view.lights.empty();
  const bool glossy = !view.scene.lambertian();
  ProfileClock clock(b.profile);
  if (b.profile) b.profile->paths += n;

  for (int segments = 1; !b.active_.empty(); ++segments) {
    const uint32_t bounce = uint32_t(segments - 1);
    // At the last vertex a BSDF direction could only find an emitter, which light sampling
    // finds alone, by solid angle nearly in proportion to the integrand where the surface is
    // Lambertian: there the light sample takes the full weight and the path ends, one
    // closest-hit ray short. A glossy lobe is far from proportional to the light's solid
    // angle (light sampling alone there gave pmj02 fireflies of 5x the RMSE on
    // teapots-glossy), so glossy scenes weigh both strategies at every vertex.
    const bool last = segments + 1 == settings.max_segments && !glossy;

    b.rays_.resize(b.active_.size());
    b.hits_.resize(b.active_.size());
    // Field by field: a Ray made whole and copied in is written in pieces and read back in
    // wider loads, which wait for the pieces (7% of anchor cornell's render time).
    for (size_t k = 0; k < b.active_.size(); ++k) {
      const auto& path = b.paths_[b.active_[k]];
      Ray& ray = b.rays_[k];
      ray.origin = path.origin, ray.direction = path.direction;
      ray.t_max = std::numeric_limits<float>::infinity(), ray.time = path.time, ray.from_camera = segments == 1;
    }
    clock.lap(&PathProfile::rest);
    view.tracer.intersect(b.rays_, b.hits_);
    clock.lap(&PathProfile::embree);
    if (b.profile) b.profile->closest_rays += b.rays_.size();

    // Emission where the paths arrive, and the vertices they scatter at: most computed in
    // vectors, the rest a path at a time.
    hit_vertices(view.tracer.surfaces(), b.hits_, b.rays_, b.hit_lanes_);
    const HitLanes& at = b.hit_lanes_;
    ScatterLanes& lanes = b.scattering_;
    b.scattering_paths_.resize(b.active_.size());
    lanes.make_room(b.active_.size());
    size_t scattering = 0;
    for (size_t k = 0; k < b.active_.size(); ++k) {
      const Hit& hit = b.hits_[k];
      auto& path = b.paths_[b.active_[k]];
      if (!hit.found()) {
        if (view.scene.environment) {
          float weight = 1.0f;
          if (segments > 1 && settings.strategy == LightStrategy::light_only) weight = 0.0f;
          if (segments > 1 && settings.strategy == LightStrategy::mis)
            weight = power_heuristic(path.bsdf_pdf, view.lights.pdf_environment(path.direction));
          path.radiance += weight * path.throughput * view.scene.environment->radiance(path.direction);
        }
        continue;
      }
      const Mesh& mesh = view.scene.meshes[hit.mesh];
      const Material& material = view.scene.materials[mesh.material];
      const bool in_lanes = !at.scalar[k];
      const PathVertex vertex =
          in_lanes ? PathVertex{mesh.triangles[hit.triangle], at.p[k], at.ng[k], at.facing[k], at.cos_out[k],
                                at.magnitude[k]}
                   : path_vertex(mesh, view.tracer.faces(hit.mesh), hit, path.direction, path.time);
      const glm::uvec3 tri = vertex.triangle;
      if (material.emissive() && vertex.cos_out > 0) {
        float weight = 1.0f;
        if (segments > 1 && settings.strategy == LightStrategy::light_only) weight = 0.0f;
        if (segments > 1 && settings.strategy == LightStrategy::mis) {
          float light_pdf = view.lights.pdf_area(hit.mesh, hit.triangle, path.previous, vertex.p, path.time) * hit.t *
                            hit.t / vertex.cos_out;
          weight = power_heuristic(path.bsdf_pdf, light_pdf);
        }
        path.radiance += weight * path.throughput *
                         surface_colour(view.scene, mesh, tri, hit.u, hit.v, material.emission, material.emission_texture);
      }
      if (segments >= settings.max_segments) continue;
      const bool plain_colour = material.albedo_texture.texture < 0 && mesh.colours.empty();
      const glm::vec3 albedo =
          in_lanes && plain_colour ? at.albedo[k] : base_colour(view.scene, mesh, tri, hit.u, hit.v);
      SurfaceBsdf bsdf{albedo};
      if (glossy) {
        const glm::vec3 texel =
            surface_colour(view.scene, mesh, tri, hit.u, hit.v, glm::vec3(1.0f), material.metallic_roughness_texture);
        bsdf = surface_bsdf(albedo, material.metallic * texel.z, material.roughness * texel.y, material.specular,
                            material.specular_colour, material.ior);
      }
      if (!reflects(bsdf)) continue;
      // The shading frame faces the incoming ray, as the vertex's facing normal does.
      const glm::vec3 ns = in_lanes ? at.shading_normal[k]
                                    : shading_normal(view.scene, mesh, material, tri, hit.u, hit.v, path.time,
                                                     vertex.ng, vertex.facing);
      b.scattering_paths_[scattering] = b.active_[k];
      lanes.p[scattering] = vertex.p, lanes.ng[scattering] = vertex.ng, lanes.facing[scattering] = vertex.facing;
      lanes.magnitude[scattering] = vertex.magnitude;
      lanes.shading_normal[scattering] = ns, lanes.albedo[scattering] = albedo, lanes.time[scattering] = path.time;
      if (glossy) {
        const glm::vec3 wo = -path.direction;
        lanes.wo[scattering] = wo, lanes.f0[scattering] = bsdf.f0;
        lanes.metallic[scattering] = bsdf.metallic, lanes.alpha[scattering] = bsdf.alpha;
        lanes.f90[scattering] = bsdf.f90;
        lanes.specular_probability[scattering] =
            settings.visible_normals ? specular_probability(bsdf, glm::dot(ns, wo)) : 0.0f;
      }
      lanes.throughput[scattering++] = path.throughput;
    }
    b.scattering_paths_.resize(scattering);
    clock.lap(&PathProfile::rest);

    const bool samples_bsdf = !(last && samples_lights);
    samples.draw(Dimension::choices, bounce, b.scattering_paths_, std::span(lanes.choices).first(scattering));
    if (samples_lights)
      samples.draw(Dimension::light, bounce, b.scattering_paths_, std::span(lanes.light_point).first(scattering));
    if (samples_bsdf)
      samples.draw(Dimension::bsdf, bounce, b.scattering_paths_, std::span(lanes.bsdf_point).first(scattering));
    clock.lap(&PathProfile::sampling);

    // The light samples, most a vector of paths at a time; glossy BSDF directions one path at
    // a time; the rest a vector of paths at a time.
    if (samples_lights) view.lights.sample(lanes, scattering);
    if (samples_bsdf && glossy)
      for (size_t k = 0; k < scattering; ++k) {
        const SurfaceBsdf bsdf{lanes.albedo[k], lanes.metallic[k], lanes.alpha[k], lanes.f0[k], lanes.f90[k]};
        const glm::vec3 wo = Frame(lanes.shading_normal[k]).to_local(lanes.wo[k]);
        lanes.local_direction[k] = sample_bsdf(bsdf, lanes.specular_probability[k], wo, lanes.bsdf_point[k]);
      }
    scatter({glossy, samples_lights, settings.strategy == LightStrategy::mis && !last, samples_bsdf,
             settings.roulette_segments > 0 && segments >= settings.roulette_segments},
            lanes, scattering);
    b.shadow_rays_.resize(scattering);
    b.shadowed_.resize(scattering);
    b.next_.resize(scattering);
    size_t shadowed = 0, next = 0;
    for (size_t k = 0; k < scattering; ++k) {
      const uint32_t id = b.scattering_paths_[k];
      auto& path = b.paths_[id];
      if (samples_lights && lanes.casts_shadow[k]) {
        Ray& ray = b.shadow_rays_[shadowed];
        ray.origin = lanes.shadow_origin[k], ray.direction = lanes.shadow_direction[k];
        ray.t_max = lanes.shadow_t_max[k], ray.time = path.time, ray.from_camera = false;
        b.shadowed_[shadowed].path = id, b.shadowed_[shadowed++].contribution = lanes.contribution[k];
      }
      if (!samples_bsdf || !lanes.goes_on[k]) continue;
      path.throughput = lanes.next_throughput[k];
      path.bsdf_pdf = lanes.next_bsdf_pdf[k];
      path.previous = lanes.p[k];
      path.origin = lanes.next_origin[k];
      path.direction = lanes.next_direction[k];
      b.next_[next++] = id;
    }
    b.shadow_rays_.resize(shadowed);
    b.shadowed_.resize(shadowed);
    b.next_.resize(next);
    b.blocked_.resize(shadowed);
    clock.lap(&PathProfile::rest);
    view.tracer.occluded(b.shadow_rays_, b.blocked_);
    clock.lap(&PathProfile::embree);
    if (b.profile) b.profile->shadow_rays += b.shadow_rays_.size();
    for (size_t k = 0; k < b.shadowed_.size(); ++k)
      if (!b.blocked_[k]) b.paths_[b.shadowed_[k].path].radiance += b.shadowed_[k].contribution;
    std::swap(b.active_, b.next_);
  }
  for (size_t k = 0; k < n; ++k) radiance[k] = b.paths_[k].radiance;
  clock.lap(&PathProfile::rest);
}

}  // namespace pmj
