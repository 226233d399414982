// bench-render: where the renderer stands against raw Embree rays and against a bare
// Lambertian path tracer, all on the same scene and camera and measured in one run, so that
// the ratios are meaningful on a noisy machine.
#include "bench/render_bench.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "bench/lane_wavefront.h"
#include "bench/timing.h"
#include "render/camera_rays.h"
#include "render/gltf_scene.h"
#include "render/path_vertex.h"
#include "render/renderer.h"
#include "render/sample_radiance.h"
#include "samplers/bits.h"
#include "samplers/hash.h"
#include "sampling/pixel_sampler.h"

namespace pmj {

namespace {

// The options, checked and resolved.
struct BenchSettings {
  int width, height;
  uint32_t spp;
  int threads;
  double seconds;
};

// Both sides of the comparison trace 5 segments, with next-event estimation at the 4
// vertices between them and no roulette, so that they cast the same rays.
constexpr int path_segments = 5;
const PathSettings renderer_settings{path_segments, 0, LightStrategy::mis};

// Keeps the compiler from discarding the work whose time we measure.
volatile uint64_t sink;

// Other jobs on a shared machine slow every figure down; the load says how far to trust them.
double load_average() {
  double load[1];
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

double peak_resident_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024;  // kilobytes on Linux
}

uint64_t triangle_count(const Scene& scene) {
  uint64_t n = 0;
  for (const Mesh& mesh : scene.meshes) n += mesh.triangles.size();
  return n;
}

// ---- the renderer ----

struct RendererFigures {
  double single = 0, parallel = 0;  // samples per second
  glm::dvec3 mean{0.0};             // image mean, to check that it solves the same problem
};

glm::dvec3 film_mean(const Film& film) {
  glm::dvec3 sum(0.0);
  uint64_t count = 0;
  for (const PixelSums& p : film.pixels) {
    sum += p.sum[0] + p.sum[1];
    count += p.samples();
  }
  return count ? sum / double(count) : sum;
}

RendererFigures measure_renderer(const SceneView& view, const Sequence& sequence, const BenchSettings& s) {
  Film film(s.width, s.height);
  // Every pass draws new samples, so the image mean keeps converging.
  auto pass = [&] { render_pass(view, sequence, renderer_settings, film, s.spp); };
  const double samples = double(s.width) * s.height * s.spp;
  RendererFigures f;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    f.single = best_rate(s.seconds, samples, pass);
  }
  {
    tbb::global_control all(tbb::global_control::max_allowed_parallelism, size_t(s.threads));
    f.parallel = best_rate(s.seconds, samples, pass);
  }
  f.mean = film_mean(film);
  return f;
}

// ---- surface points and rays shared by the ray sets and the bare tracer ----

struct Ray {
  glm::vec3 origin, direction;
};

// A shadow ray with what its light sample adds when unblocked.
struct WeightedShadowRay : ShadowRay {
  float weight;  // cos_surface cos_light / (distance^2 pdf_area) of the light sample
};

// A path vertex as the bare tracers see it: static geometry, one material, no textures.
struct SurfacePoint : PathVertex {
  const Material* material;
};

SurfacePoint surface_point(const Scene& scene, const Hit& hit, glm::vec3 direction) {
  const Mesh& mesh = scene.meshes[hit.mesh];
  return {path_vertex(mesh, hit, direction, 0.0f), &scene.materials[mesh.material]};
}

Point2 uniform_point(SplitMix64& rng) {
  uint64_t bits = rng.next();
  return {to_unit_float(high_word(bits)), to_unit_float(low_word(bits))};
}

LightSample random_light_point(const Lights& lights, glm::vec3 from, SplitMix64& rng) {
  return lights.sample(to_unit_float(rng.next_u32()), uniform_point(rng), from);
}

// The shadow ray from s to a light sample, as the renderer casts it; empty when either side
// faces away.
std::optional<WeightedShadowRay> light_shadow_ray(const SurfacePoint& s, const LightSample& light) {
  glm::vec3 to_light = light.position - s.p;
  float distance2 = glm::dot(to_light, to_light);
  glm::vec3 wi = to_light / std::sqrt(distance2);
  float cos_light = -glm::dot(light.normal, wi), cos_surface = glm::dot(s.facing, wi);
  if (cos_light <= 0 || cos_surface <= 0) return std::nullopt;
  return WeightedShadowRay{shadow_ray(s, wi, light.position), cos_surface * cos_light / (distance2 * light.pdf_area)};
}

Ray cosine_bounce(const SurfacePoint& s, SplitMix64& rng) {
  glm::vec3 wi = Frame(s.facing).to_world(cosine_hemisphere(uniform_point(rng)));
  return {leaving(s, wi), wi};
}

// ---- raw Embree rays ----

// Through the pixel centres in scanline order: the most coherent rays the camera has.
std::vector<Ray> primary_rays(const Camera& camera, int width, int height) {
  std::vector<Ray> rays;
  rays.reserve(size_t(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      CameraRay r = camera_ray(camera, float(width) / float(height), (float(x) + 0.5f) / float(width),
                               (float(y) + 0.5f) / float(height), {0.5f, 0.5f});
      rays.push_back({r.origin, r.direction});
    }
  return rays;
}

std::vector<SurfacePoint> first_hits(const SceneView& view, const std::vector<Ray>& rays) {
  std::vector<SurfacePoint> hits;
  for (const Ray& r : rays) {
    Hit hit;
    if (view.tracer.intersect(r.origin, r.direction, hit)) hits.push_back(surface_point(view.scene, hit, r.direction));
  }
  return hits;
}

std::vector<Ray> diffuse_rays(const std::vector<SurfacePoint>& hits, SplitMix64& rng) {
  std::vector<Ray> rays;
  rays.reserve(hits.size());
  for (const SurfacePoint& s : hits) rays.push_back(cosine_bounce(s, rng));
  return rays;
}

// Light points behind the surface are left out, as the renderer never traces them.
std::vector<WeightedShadowRay> light_rays(const Lights& lights, const std::vector<SurfacePoint>& hits, SplitMix64& rng) {
  std::vector<WeightedShadowRay> rays;
  for (const SurfacePoint& s : hits)
    if (auto r = light_shadow_ray(s, random_light_point(lights, s.p, rng))) rays.push_back(*r);
  return rays;
}

// The same rays eight at a time through Embree's packet API (rtcIntersect8 / rtcOccluded8),
// with every lane valid but those past the end.
template <class R>
void fill_packet(const std::vector<R>& rays, size_t first, RTCRay8& packet, int* valid) {
  for (int k = 0; k < 8; ++k) {
    const bool live = first + k < rays.size();
    valid[k] = live ? -1 : 0;
    const R& r = rays[live ? first + k : first];
    packet.org_x[k] = r.origin.x, packet.org_y[k] = r.origin.y, packet.org_z[k] = r.origin.z;
    packet.dir_x[k] = r.direction.x, packet.dir_y[k] = r.direction.y, packet.dir_z[k] = r.direction.z;
    packet.tnear[k] = 0.0f, packet.time[k] = 0.0f, packet.mask[k] = ~0u, packet.flags[k] = 0;
    if constexpr (requires { r.t_max; })
      packet.tfar[k] = r.t_max;
    else
      packet.tfar[k] = std::numeric_limits<float>::infinity();
  }
}

// The closest hits of a set of rays, or whether each shadow ray is blocked: one ray at a time
// through RayTracer, or eight at a time through the packet API.
template <bool Packets>
void trace_closest(const RayTracer& tracer, const std::vector<Ray>& rays, std::vector<Hit>& hits,
                   std::vector<char>& found) {
  hits.resize(rays.size());
  found.resize(rays.size());
  if constexpr (!Packets) {
    for (size_t k = 0; k < rays.size(); ++k) found[k] = tracer.intersect(rays[k].origin, rays[k].direction, hits[k]);
  } else {
    for (size_t first = 0; first < rays.size(); first += 8) {
      alignas(32) RTCRayHit8 packet;
      alignas(32) int valid[8];
      fill_packet(rays, first, packet.ray, valid);
      for (int k = 0; k < 8; ++k) packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      RTCIntersectContext context = RayTracer::incoherent_context();
      rtcIntersect8(valid, tracer.embree_scene(), &context, &packet);
      for (size_t k = 0; k < 8 && first + k < rays.size(); ++k) {
        found[first + k] = packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
        hits[first + k] = {packet.ray.tfar[k], packet.hit.geomID[k], packet.hit.primID[k], packet.hit.u[k],
                           packet.hit.v[k]};
      }
    }
  }
}

template <bool Packets>
void trace_shadows(const RayTracer& tracer, const std::vector<WeightedShadowRay>& rays, std::vector<char>& blocked) {
  blocked.resize(rays.size());
  if constexpr (!Packets) {
    for (size_t k = 0; k < rays.size(); ++k) blocked[k] = tracer.occluded(rays[k].origin, rays[k].direction, rays[k].t_max);
  } else {
    for (size_t first = 0; first < rays.size(); first += 8) {
      alignas(32) RTCRay8 packet;
      alignas(32) int valid[8];
      fill_packet(rays, first, packet, valid);
      RTCIntersectContext context = RayTracer::incoherent_context();
      rtcOccluded8(valid, tracer.embree_scene(), &context, &packet);
      for (size_t k = 0; k < 8 && first + k < rays.size(); ++k) blocked[first + k] = packet.tfar[k] < 0.0f;
    }
  }
}

// Rays per second of one pass over `rays`, one at a time or eight at a time.
template <bool Packets>
double closest_hit_rate(const RayTracer& tracer, const std::vector<Ray>& rays, double seconds) {
  std::vector<Hit> hits;
  std::vector<char> found;
  return best_rate(seconds, double(rays.size()), [&] {
    trace_closest<Packets>(tracer, rays, hits, found);
    sink = std::count(found.begin(), found.end(), 1);
  });
}

template <bool Packets>
double occlusion_rate(const RayTracer& tracer, const std::vector<WeightedShadowRay>& rays, double seconds) {
  std::vector<char> blocked;
  return best_rate(seconds, double(rays.size()), [&] {
    trace_shadows<Packets>(tracer, rays, blocked);
    sink = std::count(blocked.begin(), blocked.end(), 1);
  });
}

struct RayFigures {
  double primary, incoherent, shadow;  // rays per second
  double primary_packets, incoherent_packets, shadow_packets;
  size_t hits;                         // primary hits: the origins of the other two sets
};

// The sets are built and dropped one at a time, after the renderer's memory is taken.
RayFigures measure_rays(const SceneView& view, const BenchSettings& s) {
  RayFigures f{};
  std::vector<SurfacePoint> hits;
  {
    std::vector<Ray> primary = primary_rays(view.scene.camera, s.width, s.height);
    hits = first_hits(view, primary);
    f.primary = closest_hit_rate<false>(view.tracer, primary, s.seconds);
    f.primary_packets = closest_hit_rate<true>(view.tracer, primary, s.seconds);
  }
  if (hits.empty()) throw std::runtime_error("bench-render: the camera sees no geometry");
  f.hits = hits.size();
  SplitMix64 rng(1);
  const std::vector<Ray> diffuse = diffuse_rays(hits, rng);
  f.incoherent = closest_hit_rate<false>(view.tracer, diffuse, s.seconds);
  f.incoherent_packets = closest_hit_rate<true>(view.tracer, diffuse, s.seconds);
  const std::vector<WeightedShadowRay> shadow = light_rays(view.lights, hits, rng);
  f.shadow = occlusion_rate<false>(view.tracer, shadow, s.seconds);
  f.shadow_packets = occlusion_rate<true>(view.tracer, shadow, s.seconds);
  return f;
}

// ---- the bare path tracer ----

struct PathTotals {
  glm::dvec3 radiance{0.0};
  uint64_t paths = 0, closest_rays = 0, shadow_rays = 0;
};

// The least a Lambertian path tracer with next-event estimation must do: geometric normals,
// one light sample and one cosine bounce per vertex, no MIS, uniform random numbers.
glm::vec3 bare_path(const SceneView& view, Ray ray, SplitMix64& rng, PathTotals& totals) {
  constexpr float inv_pi = std::numbers::inv_pi_v<float>;
  glm::vec3 radiance(0.0f), throughput(1.0f);
  for (int segment = 1;; ++segment) {
    Hit hit;
    ++totals.closest_rays;
    if (!view.tracer.intersect(ray.origin, ray.direction, hit)) break;
    SurfacePoint s = surface_point(view.scene, hit, ray.direction);
    // Emitters met by a bounce are next-event estimation's share: count only those seen directly.
    if (segment == 1 && s.cos_out > 0) radiance += s.material->emission;
    // Where the renderer's paths end: on a black surface, and after the light sample of the
    // last vertex, so that both tracers cast the same rays.
    if (!reflects(s.material->albedo)) break;
    glm::vec3 reflectance = s.material->albedo * inv_pi;
    LightSample light = random_light_point(view.lights, s.p, rng);
    if (auto shadow = light_shadow_ray(s, light)) {
      ++totals.shadow_rays;
      if (!view.tracer.occluded(shadow->origin, shadow->direction, shadow->t_max))
        radiance += throughput * reflectance * shadow->weight * light.radiance;
    }
    if (segment + 1 == path_segments) break;
    ray = cosine_bounce(s, rng);
    throughput *= s.material->albedo;  // f cos / pdf for a cosine-distributed direction
  }
  return radiance;
}

struct BareFigures {
  double rate;  // paths per second
  PathTotals totals;
};

// One path per pixel, scanline order, jittered in the pixel as the renderer's box filter.
BareFigures measure_bare(const SceneView& view, const BenchSettings& s) {
  BareFigures f{};
  uint64_t seed = 0;  // a new stream for every image
  const float aspect = float(s.width) / float(s.height);
  f.rate = best_rate(s.seconds, double(s.width) * s.height, [&] {
    SplitMix64 rng(++seed);
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        Point2 jitter = uniform_point(rng);
        CameraRay r = camera_ray(view.scene.camera, aspect, (float(x) + jitter.x) / float(s.width),
                                 (float(y) + jitter.y) / float(s.height), {0.5f, 0.5f});
        f.totals.radiance += glm::dvec3(bare_path(view, {r.origin, r.direction}, rng, f.totals));
        ++f.totals.paths;
      }
  });
  return f;
}

// ---- the bare tracer as a wavefront ----

// The bare tracer's paths advanced a batch at a time, segment by segment: every closest-hit
// ray of a segment is traced before any hit is shaded, and every shadow ray after. What
// batching alone, and 8-wide packets on top of it, would buy a renderer whose shading stayed
// scalar.
constexpr int wave_batch = 4096;

struct WaveFigures {
  double rate;      // paths per second
  glm::dvec3 mean;  // radiance per path
};

// The pixels of the image in batches of wave_batch, each path with a stream of its own.
template <bool Packets>
WaveFigures measure_wave(const SceneView& view, const BenchSettings& s) {
  constexpr float inv_pi = std::numbers::inv_pi_v<float>;
  const float aspect = float(s.width) / float(s.height);
  const int pixels = s.width * s.height;
  std::vector<SplitMix64> rng;
  std::vector<glm::vec3> throughput, radiance;
  std::vector<Ray> rays, next_rays;
  std::vector<int> path, next_path;  // the batch's path each ray belongs to
  std::vector<Hit> hits;
  std::vector<char> found, blocked;
  std::vector<WeightedShadowRay> shadows;
  std::vector<std::pair<int, glm::vec3>> unoccluded;  // what each shadow ray adds to which path
  glm::dvec3 total(0.0);
  uint64_t seed = 0, paths = 0;
  const double rate = best_rate(s.seconds, double(pixels), [&] {
    ++seed;
    for (int start = 0; start < pixels; start += wave_batch) {
      const int count = std::min(wave_batch, pixels - start);
      rng.clear(), rays.clear(), path.clear();
      throughput.assign(size_t(count), glm::vec3(1.0f));
      radiance.assign(size_t(count), glm::vec3(0.0f));
      for (int k = 0; k < count; ++k) {
        const int pixel = start + k;
        rng.emplace_back(mix64(seed) ^ uint64_t(pixel));
        const Point2 jitter = uniform_point(rng.back());
        CameraRay r = camera_ray(view.scene.camera, aspect, (float(pixel % s.width) + jitter.x) / float(s.width),
                                 (float(pixel / s.width) + jitter.y) / float(s.height), {0.5f, 0.5f});
        rays.push_back({r.origin, r.direction});
        path.push_back(k);
      }
      for (int segment = 1; !rays.empty(); ++segment) {
        trace_closest<Packets>(view.tracer, rays, hits, found);
        shadows.clear(), unoccluded.clear(), next_rays.clear(), next_path.clear();
        for (size_t r = 0; r < rays.size(); ++r) {
          if (!found[r]) continue;
          const int k = path[r];
          const SurfacePoint sp = surface_point(view.scene, hits[r], rays[r].direction);
          if (segment == 1 && sp.cos_out > 0) radiance[k] += sp.material->emission;
          if (!reflects(sp.material->albedo)) continue;
          const LightSample light = random_light_point(view.lights, sp.p, rng[k]);
          if (auto shadow = light_shadow_ray(sp, light)) {
            shadows.push_back(*shadow);
            unoccluded.emplace_back(k, throughput[k] * sp.material->albedo * inv_pi * shadow->weight * light.radiance);
          }
          if (segment + 1 == path_segments) continue;
          next_rays.push_back(cosine_bounce(sp, rng[k]));
          next_path.push_back(k);
          throughput[k] *= sp.material->albedo;
        }
        trace_shadows<Packets>(view.tracer, shadows, blocked);
        for (size_t r = 0; r < shadows.size(); ++r)
          if (!blocked[r]) radiance[unoccluded[r].first] += unoccluded[r].second;
        std::swap(rays, next_rays), std::swap(path, next_path);
      }
      for (const glm::vec3& l : radiance) total += glm::dvec3(l);
      paths += uint64_t(count);
    }
  });
  return {rate, total / double(paths)};
}

// ---- the share of render time spent drawing samples ----

// The dimensions each sample draws, in order, each sample's list closed by end_of_sample.
constexpr uint16_t end_of_sample = 0xffff;

// A draw as (dimension, bounce) in one word: the dimension below, the bounce above.
template <class S>
struct RecordingSamples {
  PixelSampler<S>& samples;
  std::vector<uint16_t>& drawn;
  Point2 get(Dimension dimension, uint32_t bounce = 0) {
    drawn.push_back(uint16_t(uint32_t(dimension) | bounce << 8));
    return samples.get(dimension, bounce);
  }
};

struct SamplingFigures {
  std::string sequence;
  double render_rate = 0;       // samples per second, 1 thread
  double draw_rate = 0;         // the same samples' draws alone, samples per second
  double draws_per_sample = 0;  // 2D points
};

// Renders one pass on one thread, recording every draw; then times the pass and the same
// draws replayed without tracing, in the same order, pattern set-up included.
SamplingFigures measure_sampling(const SceneView& view, const std::string& name, const BenchSettings& s) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  set_render_float_modes();
  const Sequence sequence = make_sequence(name, 1);
  const bool moving = view.scene.moving();
  const double samples = double(s.width) * s.height * s.spp;
  SamplingFigures f{name};
  std::visit(
      [&](const auto& seq) {
        using S = std::decay_t<decltype(seq)>;
        std::vector<uint16_t> drawn;
        PixelSampler<S> pixel(seq);
        for (int y = 0; y < s.height; ++y)
          for (int x = 0; x < s.width; ++x) {
            pixel.start_pixel(x, y);
            for (uint32_t i = 0; i < s.spp; ++i) {
              pixel.start(i);
              RecordingSamples<S> recording{pixel, drawn};
              sample_radiance(view, renderer_settings, recording, s.width, s.height, x, y, moving, PixelSampling::box);
              drawn.push_back(end_of_sample);
            }
          }
        f.draws_per_sample = double(drawn.size()) / samples - 1.0;
        f.render_rate = best_rate(s.seconds, samples, [&] {
          Film film(s.width, s.height);  // the samples recorded, not later ones
          render_pass(view, sequence, renderer_settings, film, s.spp);
        });
        f.draw_rate = best_rate(s.seconds, samples, [&] {
          uint32_t bits = 0;
          const uint16_t* next = drawn.data();
          for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
              pixel.start_pixel(x, y);
              for (uint32_t i = 0; i < s.spp; ++i, ++next) {
                pixel.start(i);
                for (; *next != end_of_sample; ++next)
                  bits ^= std::bit_cast<uint32_t>(pixel.get(Dimension(*next & 0xff), *next >> 8u).x);
                bits += uint32_t(pixel.sample_class());  // the film's class split draws too
              }
            }
          sink = bits;
        });
      },
      sequence);
  return f;
}

// ---- the report ----

void print_mean(const char* name, glm::dvec3 mean) {
  std::printf("  %-30s %.4f %.4f %.4f\n", name, mean.x, mean.y, mean.z);
}

// The vectorised wavefront, watertight and not, or nothing on a CPU without AVX2.
struct LaneFigures {
  LaneWavefrontFigures watertight, fast;
};

void print_report(const BenchSettings& s, const RayFigures& rays, const BareFigures& bare,
                  const WaveFigures& wave_single, const WaveFigures& wave_packets,
                  const std::optional<LaneFigures>& lanes, const RendererFigures& pmj02,
                  const RendererFigures& random, const std::vector<SamplingFigures>& sampling) {
  std::printf("\nraw Embree rays, 1 thread                       Mrays/s\n");
  std::printf("  %-44s %7.2f\n", "coherent primary (pixel centres, scanlines)", 1e-6 * rays.primary);
  std::printf("  %-44s %7.2f\n", "incoherent (cosine about the normal)", 1e-6 * rays.incoherent);
  std::printf("  %-44s %7.2f\n", "shadow (to random points on the lights)", 1e-6 * rays.shadow);
  std::printf("  %-44s %7.2f\n", "primary, 8-wide packets (rtcIntersect8)", 1e-6 * rays.primary_packets);
  std::printf("  %-44s %7.2f\n", "incoherent, 8-wide packets", 1e-6 * rays.incoherent_packets);
  std::printf("  %-44s %7.2f\n", "shadow, 8-wide packets (rtcOccluded8)", 1e-6 * rays.shadow_packets);
  std::printf("  (from %zu primary hits)\n", rays.hits);

  std::printf("\n%d-segment paths, 1 thread, ratio: over the bare tracer\n", path_segments);
  std::printf("  %-30s %9s %6s\n", "", "Mpaths/s", "ratio");
  std::printf("  %-30s %9.3f %6.3f\n", "bare tracer (SplitMix64)", 1e-6 * bare.rate, 1.0);
  std::printf("  %-30s %9.3f %6.3f\n", "bare, wavefront, single rays", 1e-6 * wave_single.rate,
              wave_single.rate / bare.rate);
  std::printf("  %-30s %9.3f %6.3f\n", "bare, wavefront, 8-wide packets", 1e-6 * wave_packets.rate,
              wave_packets.rate / bare.rate);
  if (lanes)
    std::printf("  %-30s %9.3f %6.3f\n", "bare, wavefront, vectorised", 1e-6 * lanes->watertight.rate,
                lanes->watertight.rate / bare.rate);
  std::printf("  (the wavefront: batches of %d paths, each segment's rays traced before any is shaded;\n"
              "  vectorised: 8-wide packets, the hits shaded 8 at a time with AVX2, light points by area)\n",
              wave_batch);
  std::printf("  %-30s %9.3f %6.3f\n", "renderer, pmj02", 1e-6 * pmj02.single, pmj02.single / bare.rate);
  std::printf("  %-30s %9.3f %6.3f\n", "renderer, random", 1e-6 * random.single, random.single / bare.rate);

  std::printf("\nrenderer, %u spp per %dx%d pass   Msamples/s\n", s.spp, s.width, s.height);
  std::printf("  %-12s %9s %9s %9s %11s\n", "", "1 thread", "threads", "scaling", "per thread");
  std::printf("  %-12s %9s %9d\n", "", "", s.threads);
  for (auto [name, f] : {std::pair{"pmj02", &pmj02}, std::pair{"random", &random}})
    std::printf("  %-12s %9.3f %9.3f %9.2f %11.2f\n", name, 1e-6 * f->single, 1e-6 * f->parallel,
                f->parallel / f->single, f->parallel / f->single / s.threads);

  if (lanes) {
    // Embree's calls alone, inside the leanest tracer: what a renderer's path cannot go below.
    std::printf("\nthe vectorised wavefront's time per path, 1 thread      us/path   in Embree   the rest\n");
    for (auto [name, f] : {std::pair{"watertight intersection (as rendered)", &lanes->watertight},
                           std::pair{"Embree's robust mode off", &lanes->fast}})
      std::printf("  %-44s %9.3f %11.3f %10.3f\n", name, 1e6 / f->rate, 1e6 * f->embree_fraction / f->rate,
                  1e6 * (1 - f->embree_fraction) / f->rate);
  } else {
    std::printf("\n(the vectorised wavefront needs AVX2 and FMA, which this CPU lacks)\n");
  }

  const PathTotals& t = bare.totals;
  double closest = double(t.closest_rays) / double(t.paths), shadow = double(t.shadow_rays) / double(t.paths);
  std::printf("\nrays per path of the bare tracer: %.2f closest-hit + %.2f shadow = %.2f\n", closest, shadow,
              closest + shadow);
  // A path that did nothing but trace its rays, at the raw rates: what no shading, sampling
  // or wavefront scheme can pass on this Embree.
  std::printf("ceiling, the rays alone at the raw rates: single rays %.3f Mpaths/s, 8-wide packets %.3f\n",
              1e-6 / (1 / rays.primary + (closest - 1) / rays.incoherent + shadow / rays.shadow),
              1e-6 / (1 / rays.primary_packets + (closest - 1) / rays.incoherent_packets +
                      shadow / rays.shadow_packets));
  std::printf("time per path in incoherent rays (the raw rate over the path rate): bare tracer %.2f, "
              "renderer pmj02 %.2f, random %.2f\n",
              rays.incoherent / bare.rate, rays.incoherent / pmj02.single, rays.incoherent / random.single);
  // Both sequences drive the same integrator, so the difference is what pmj02's samples
  // cost beyond a hash per draw.
  std::printf("pmj02 over random: %.1f%% of the renderer's time per sample\n",
              100.0 * (1.0 - pmj02.single / random.single));

  std::printf("\nshare of render time drawing samples, 1 thread, %u spp per pass: the pass's draws\n"
              "replayed without tracing (pattern set-up and class included) over the whole pass\n", s.spp);
  std::printf("  %-12s %12s %14s %10s %8s\n", "", "Msamples/s", "draws/sample", "ns/draw", "share");
  for (const SamplingFigures& f : sampling)
    std::printf("  %-12s %12.3f %14.2f %10.1f %7.1f%%\n", f.sequence.c_str(), 1e-6 * f.render_rate,
                f.draws_per_sample, 1e9 / (f.draw_rate * f.draws_per_sample), 100.0 * f.render_rate / f.draw_rate);

  std::printf("\nimage mean, RGB (a check that all of them solve the same problem; the bare\n"
              "tracers ignore shading normals)\n");
  print_mean("bare tracer", t.radiance / double(t.paths));
  print_mean("bare, wavefront, single rays", wave_single.mean);
  print_mean("bare, wavefront, packets", wave_packets.mean);
  if (lanes) {
    print_mean("bare, wavefront, vectorised", lanes->watertight.mean);
    print_mean("  robust mode off", lanes->fast.mean);
  }
  print_mean("renderer, pmj02", pmj02.mean);
  print_mean("renderer, random", random.mean);
}

}  // namespace

void run_render_bench(const RenderBenchOptions& o) {
  const double start_mib = peak_resident_mib();
  const int width = o.width, height = o.height;
  const BenchSettings s{width, height, o.spp, o.threads > 0 ? o.threads : tbb::info::default_concurrency(),
                        o.seconds};
  std::vector<std::string> warnings;
  Scene scene = load_gltf_scene(o.scene, {}, warnings);
  for (const auto& w : warnings) std::fprintf(stderr, "pmjtrace: warning: %s\n", w.c_str());
  RayTracer tracer(scene);
  Lights lights(scene);
  if (lights.empty()) throw std::runtime_error("bench-render: the scene has no emitters");
  SceneView view{scene, tracer, lights};
  std::printf("%s: %llu triangles, %dx%d, %d threads, load average %.2f\n"
              "rates are the best of 3 timings of at least %.2g s\n",
              o.scene.c_str(), (unsigned long long)triangle_count(scene), width, height, s.threads, load_average(),
              s.seconds);
  std::fflush(stdout);

  // The renderer goes first, so that its memory is not mixed with the ray sets'.
  RendererFigures pmj02 = measure_renderer(view, make_sequence("pmj02", 1), s);
  RendererFigures random = measure_renderer(view, make_sequence("random", 1), s);
  const double render_mib = peak_resident_mib();
  std::vector<SamplingFigures> sampling;
  for (const auto& name : o.sequences)
    sampling.push_back(measure_sampling(view, name, s));

  set_render_float_modes();  // render_pass sets them in its own workers
  RayFigures rays = measure_rays(view, s);
  BareFigures bare = measure_bare(view, s);
  const WaveFigures wave_single = measure_wave<false>(view, s), wave_packets = measure_wave<true>(view, s);
  std::optional<LaneFigures> lanes;
  if (lane_wavefront_supported()) {
    const RayTracer fast_tracer(scene, Intersection::fast);
    const SceneView fast_view{scene, fast_tracer, lights};
    lanes = LaneFigures{measure_lane_wavefront(view, width, height, path_segments, wave_batch, s.seconds),
                        measure_lane_wavefront(fast_view, width, height, path_segments, wave_batch, s.seconds)};
  }

  print_report(s, rays, bare, wave_single, wave_packets, lanes, pmj02, random, sampling);
  std::printf("\npeak resident memory after rendering %dx%d: %.1f MiB (%.1f MiB before loading the scene)\n",
              width, height, render_mib, start_mib);
  std::printf("load average at the end: %.2f\n", load_average());
}

}  // namespace pmj
