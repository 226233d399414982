// bench-render: where the renderer stands against the raw speed of Embree's rays on the same
// scene and camera, and where a path's time goes, all measured in one run so that the ratios
// are meaningful on a noisy machine.
#include "bench/render_bench.h"

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "bench/timing.h"
#include "render/camera_rays.h"
#include "render/gltf_scene.h"
#include "render/path_vertex.h"
#include "render/scene_lighting.h"
#include "render/renderer.h"
#include "samplers/bits.h"
#include "samplers/hash.h"

namespace pmj {

namespace {

// The options, checked and resolved.
struct BenchSettings {
  int width, height;
  uint32_t spp;
  int threads;
  double seconds;
};

// Mitsuba's and Cycles' conventions on the anchors: 5 segments, next-event estimation at
// the 4 vertices between them, no roulette.
const PathSettings renderer_settings{5, 0, LightStrategy::mis};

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

// ---- raw Embree rays ----

Point2 uniform_point(SplitMix64& rng) {
  uint64_t bits = rng.next();
  return {to_unit_float(high_word(bits)), to_unit_float(low_word(bits))};
}

// Through the pixel centres in scanline order: the most coherent rays the camera has.
std::vector<Ray> primary_rays(const Camera& camera, int width, int height) {
  std::vector<Ray> rays;
  rays.reserve(size_t(width) * height);
  const CameraRays camera_ray(camera, float(width) / float(height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      CameraRay r = camera_ray((float(x) + 0.5f) / float(width), (float(y) + 0.5f) / float(height), {0.5f, 0.5f});
      rays.push_back({r.origin, r.direction, std::numeric_limits<float>::infinity(), 0.0f, true});
    }
  return rays;
}

std::vector<PathVertex> first_hits(const SceneView& view, const std::vector<Ray>& rays) {
  std::vector<Hit> hits(rays.size());
  view.tracer.intersect(rays, hits);
  std::vector<PathVertex> vertices;
  for (size_t k = 0; k < rays.size(); ++k)
    if (hits[k].found())
      vertices.push_back(
          path_vertex(view.scene.meshes[hits[k].mesh], view.tracer.faces(hits[k].mesh), hits[k], rays[k].direction, 0.0f));
  return vertices;
}

// Cosine-distributed about the geometric normal: bounce rays.
std::vector<Ray> diffuse_rays(const std::vector<PathVertex>& hits, SplitMix64& rng) {
  std::vector<Ray> rays;
  rays.reserve(hits.size());
  for (const PathVertex& v : hits) {
    glm::vec3 wi = Frame(v.facing).to_world(cosine_hemisphere(uniform_point(rng)));
    rays.push_back({leaving(v, wi), wi, std::numeric_limits<float>::infinity(), 0.0f});
  }
  return rays;
}

// To random points on the lights; those behind either surface are left out, as the
// renderer never traces them.
std::vector<Ray> light_rays(const Lights& lights, const std::vector<PathVertex>& hits, SplitMix64& rng) {
  std::vector<Ray> rays;
  for (const PathVertex& v : hits) {
    const LightSample light = lights.sample(to_unit_float(rng.next_u32()), uniform_point(rng), v.p);
    if (!(light.pdf > 0) || glm::dot(v.facing, light.wi) <= 0) continue;
    if (light.infinite) {
      rays.push_back({leaving(v, light.wi), light.wi, std::numeric_limits<float>::infinity(), 0.0f});
      continue;
    }
    const ShadowRay s = shadow_ray(v, light.wi, light.position);
    rays.push_back({s.origin, s.direction, s.t_max, 0.0f});
  }
  return rays;
}

// Rays per second of one pass over `rays`, one at a time or in the tracer's packets.
double closest_hit_rate(const RayTracer& tracer, const std::vector<Ray>& rays, bool packets, double seconds) {
  std::vector<Hit> hits(rays.size());
  return best_rate(seconds, double(rays.size()), [&] {
    uint64_t found = 0;
    if (packets) {
      tracer.intersect(rays, hits);
      for (const Hit& h : hits) found += h.found();
    } else {
      for (const Ray& r : rays) found += tracer.intersect(r.origin, r.direction, hits[0], r.t_max);
    }
    sink = found;
  });
}

double occlusion_rate(const RayTracer& tracer, const std::vector<Ray>& rays, bool packets, double seconds) {
  std::vector<uint8_t> blocked(rays.size());
  return best_rate(seconds, double(rays.size()), [&] {
    uint64_t n = 0;
    if (packets) {
      tracer.occluded(rays, blocked);
      for (uint8_t b : blocked) n += b;
    } else {
      for (const Ray& r : rays) n += tracer.occluded(r.origin, r.direction, r.t_max);
    }
    sink = n;
  });
}

struct RayFigures {
  double primary[2], incoherent[2], shadow[2];  // rays per second: single rays, packets
  size_t hits;                                  // primary hits: the origins of the other two sets
};

RayFigures measure_rays(const SceneView& view, const BenchSettings& s) {
  RayFigures f{};
  const std::vector<Ray> primary = primary_rays(view.scene.camera, s.width, s.height);
  const std::vector<PathVertex> hits = first_hits(view, primary);
  if (hits.empty()) throw std::runtime_error("bench-render: the camera sees no geometry");
  f.hits = hits.size();
  SplitMix64 rng(1);
  const std::vector<Ray> diffuse = diffuse_rays(hits, rng), shadow = light_rays(view.lights, hits, rng);
  for (int packets = 0; packets < 2; ++packets) {
    f.primary[packets] = closest_hit_rate(view.tracer, primary, packets, s.seconds);
    f.incoherent[packets] = closest_hit_rate(view.tracer, diffuse, packets, s.seconds);
    f.shadow[packets] = occlusion_rate(view.tracer, shadow, packets, s.seconds);
  }
  return f;
}

// ---- the renderer ----

struct RendererFigures {
  std::string sequence;
  double single = 0, parallel = 0;  // samples per second
  PathProfile profile;              // one thread
  glm::dvec3 mean{0.0};             // image mean, to check that every run solves the same problem
};

glm::dvec3 film_mean(const Film& film) {
  glm::dvec3 sum(0.0);
  uint64_t count = 0;
  for (const PixelSums& p : film.pixels) {
    sum += p.total();
    count += p.samples();
  }
  return count ? sum / double(count) : sum;
}

RendererFigures measure_renderer(const SceneView& view, const std::string& name, const BenchSettings& s) {
  const Sequence sequence = make_sequence(name, 1);
  Film film(s.width, s.height);
  // Every pass draws new samples, so the image mean keeps converging.
  auto pass = [&] { render_pass(view, sequence, renderer_settings, film, s.spp); };
  const double samples = double(s.width) * s.height * s.spp;
  RendererFigures f;
  f.sequence = name;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    f.single = best_rate(s.seconds, samples, pass);
    Film profiled(s.width, s.height);
    render_pass(view, sequence, renderer_settings, profiled, s.spp, {}, ClassSplit::sequence, &f.profile);
  }
  {
    tbb::global_control all(tbb::global_control::max_allowed_parallelism, size_t(s.threads));
    f.parallel = best_rate(s.seconds, samples, pass);
  }
  f.mean = film_mean(film);
  return f;
}

// ---- the report ----

void print_rays(const char* title, const RayFigures& rays, int width) {
  std::printf("\nraw Embree rays, %s, 1 thread           Mrays/s: single   %2d-wide packets\n", title, width);
  std::printf("  %-44s %7.2f %9.2f\n", "coherent primary (pixel centres, scanlines)", 1e-6 * rays.primary[0],
              1e-6 * rays.primary[1]);
  std::printf("  %-44s %7.2f %9.2f\n", "incoherent (cosine about the normal)", 1e-6 * rays.incoherent[0],
              1e-6 * rays.incoherent[1]);
  std::printf("  %-44s %7.2f %9.2f\n", "shadow (to random points on the lights)", 1e-6 * rays.shadow[0],
              1e-6 * rays.shadow[1]);
}

void print_renderers(const char* title, const BenchSettings& s, const RayFigures& rays,
                     const std::vector<RendererFigures>& renderers) {
  std::printf("\nrenderer, %s, %u spp per %dx%d pass: Msamples/s, and a path's time on 1 thread\n", title, s.spp,
              s.width, s.height);
  std::printf("  %-12s %9s %9s %8s %9s %9s %9s %9s %9s\n", "", "1 thread", "threads", "scaling", "us/path",
              "Embree", "sampling", "the rest", "ceiling");
  std::printf("  %-12s %9s %9d\n", "", "", s.threads);
  for (const RendererFigures& f : renderers) {
    const PathProfile& p = f.profile;
    const double paths = double(p.paths);
    // The rays alone at the raw packet rates: what no shading or sampling scheme can pass.
    const double closest = double(p.closest_rays) / paths, shadow = double(p.shadow_rays) / paths;
    const double ceiling =
        1 / (1 / rays.primary[1] + (closest - 1) / rays.incoherent[1] + shadow / rays.shadow[1]);
    std::printf("  %-12s %9.3f %9.3f %8.2f %9.3f %8.1f%% %8.1f%% %8.1f%% %9.3f\n", f.sequence.c_str(),
                1e-6 * f.single, 1e-6 * f.parallel, f.parallel / f.single, 1e6 / f.single,
                100 * p.embree / p.seconds(), 100 * p.sampling / p.seconds(), 100 * p.rest / p.seconds(),
                1e-6 * ceiling);
  }
  const PathProfile& p = renderers.front().profile;
  std::printf("  (%s: %.2f closest-hit and %.2f shadow rays per path; shares of the profiled pass's time;\n"
              "  ceiling: Mpaths/s if a path did nothing but trace its rays at the raw packet rates)\n",
              renderers.front().sequence.c_str(), double(p.closest_rays) / double(p.paths),
              double(p.shadow_rays) / double(p.paths));
}

}  // namespace

void run_render_bench(const RenderBenchOptions& o) {
  const double start_mib = peak_resident_mib();
  const BenchSettings s{o.width, o.height, o.spp, o.threads > 0 ? o.threads : tbb::info::default_concurrency(),
                        o.seconds};
  std::vector<std::string> warnings;
  Scene scene = load_gltf_scene(o.scene, {}, warnings);
  light_scene(scene, {}, warnings);
  for (const auto& w : warnings) std::fprintf(stderr, "pmjtrace: warning: %s\n", w.c_str());
  Lights lights(scene);
  if (lights.empty()) throw std::runtime_error("bench-render: the scene has no emitters");
  std::printf("%s: %llu triangles, %dx%d, %d threads, load average %.2f\n"
              "rates are the best of 3 timings of at least %.2g s\n",
              o.scene.c_str(), (unsigned long long)triangle_count(scene), s.width, s.height, s.threads,
              load_average(), s.seconds);
  std::fflush(stdout);

  double render_mib = 0;
  std::vector<glm::dvec3> means;
  for (Intersection intersection : {Intersection::watertight, Intersection::fast}) {
    const RayTracer tracer(scene, intersection);
    const SceneView view{scene, tracer, lights};
    const std::string title = "--intersection " + std::string(intersection_name(intersection));
    std::vector<RendererFigures> renderers;
    for (const auto& name : o.sequences) renderers.push_back(measure_renderer(view, name, s));
    if (render_mib == 0) render_mib = peak_resident_mib();
    set_render_float_modes();  // render_pass sets them in its own workers
    const RayFigures rays = measure_rays(view, s);
    print_rays(title.c_str(), rays, tracer.packet_width());
    print_renderers(title.c_str(), s, rays, renderers);
    for (const RendererFigures& f : renderers) means.push_back(f.mean);
    std::fflush(stdout);
  }

  std::printf("\nimage mean, RGB (a check that every run solves the same problem)\n");
  for (size_t k = 0; k < means.size(); ++k)
    std::printf("  %-12s %-12s %.4f %.4f %.4f\n", o.sequences[k % o.sequences.size()].c_str(),
                k < o.sequences.size() ? "watertight" : "fast", means[k].x, means[k].y, means[k].z);
  std::printf("\npeak resident memory after rendering %dx%d: %.1f MiB (%.1f MiB before loading the scene)\n",
              s.width, s.height, render_mib, start_mib);
  std::printf("load average at the end: %.2f\n", load_average());
}

}  // namespace pmj
