#include "render/renderer.h"

#include <algorithm>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include <pmmintrin.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include "render/camera_rays.h"
#include "sampling/pixel_sampler.h"

namespace pmj {

// Doing it in every worker also keeps the arithmetic the same on every thread.
void set_render_float_modes() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

namespace {

constexpr int max_logged_non_finite = 8;
// Tiles are fixed squares of the image, and a tile's samples form its batches in a fixed
// order (pixels row by row, each pixel's samples in index order), so a batch holds the same
// samples whatever the thread count.
constexpr int tile_size = 16;
constexpr size_t batch_capacity = 4096;
constexpr size_t min_batched_run = 8;

struct SampleRequest {
  int x, y;
  uint32_t index;
};

// The draws of a batch's paths from their pixels' patterns. Paths come in pixel order: each
// run of one pixel's paths is one batched draw from the pattern, made once.
template <class S>
class BatchSamples {
 public:
  BatchSamples(PixelSampler<S>& sampler, std::span<const SampleRequest> requests)
      : sampler_(sampler), requests_(requests) {}

  void draw(Dimension dimension, uint32_t bounce, std::span<const uint32_t> paths, std::span<Point2> out) {
    indices_.resize(paths.size());
    for (size_t first = 0, end; first < paths.size(); first = end) {
      start(paths[first]);
      const SampleRequest& r = requests_[paths[first]];
      for (end = first; end < paths.size() && requests_[paths[end]].x == r.x && requests_[paths[end]].y == r.y; ++end)
        indices_[end] = requests_[paths[end]].index;
      // A run shorter than a vector costs more batched than drawn one index at a time.
      if (end - first < min_batched_run) {
        for (size_t k = first; k < end; ++k) {
          sampler_.start(indices_[k]);
          out[k] = sampler_.get(dimension, bounce);
        }
        continue;
      }
      sampler_.get(dimension, bounce, std::span(indices_).subspan(first, end - first), out.subspan(first, end - first));
    }
  }
  int sample_class(uint32_t path) {
    start(path);
    return sampler_.sample_class();
  }

 private:
  // The sampler keeps the patterns it has made while the pixel stays the same.
  void start(uint32_t path) {
    const SampleRequest& r = requests_[path];
    if (!started_ || r.x != x_ || r.y != y_) sampler_.start_pixel(r.x, r.y), x_ = r.x, y_ = r.y, started_ = true;
    sampler_.start(r.index);
  }

  PixelSampler<S>& sampler_;
  std::span<const SampleRequest> requests_;
  std::vector<uint32_t> indices_;
  bool started_ = false;
  int x_ = 0, y_ = 0;
};

// A batch's requests and what becomes of them, kept from batch to batch.
struct BatchBuffers {
  std::vector<SampleRequest> requests;
  std::vector<uint32_t> all;
  std::vector<Point2> pixel, lens, time;
  std::vector<PathStart> starts;
  std::vector<int> classes;
  std::vector<glm::vec3> radiance;
  PathBuffers paths;
  PathProfile profile;
};

struct ImageSampling {
  int width, height;
  SampleLayout layout;
  bool moving, lens_drawn;
};

// The radiance of every sample in `b.requests`: their camera rays from the pixel, lens and
// time dimensions, then their paths; and their classes, by the sequence's rule.
template <class S>
void render_batch(const SceneView& view, const PathSettings& settings, const ImageSampling& image,
                  PixelSampler<S>& sampler, BatchBuffers& b) {
  const size_t n = b.requests.size();
  ProfileClock clock(b.paths.profile);
  BatchSamples<S> samples(sampler, b.requests);
  b.all.resize(n);
  std::iota(b.all.begin(), b.all.end(), 0u);
  auto draw = [&](bool drawn, Dimension dimension, std::vector<Point2>& out) {
    out.resize(n);
    if (drawn) samples.draw(dimension, 0, b.all, out);
    else std::fill(out.begin(), out.end(), Point2{0.5f, 0.5f});
  };
  draw(image.layout.pixel == PixelSampling::box, Dimension::pixel, b.pixel);
  draw(image.lens_drawn, Dimension::lens, b.lens);
  // Static scenes draw no time: the dimension stays unused and nothing else shifts.
  draw(image.moving, Dimension::time, b.time);
  clock.lap(&PathProfile::sampling);
  b.starts.resize(n);
  const CameraRays camera_ray(view.scene.camera, float(image.width) / float(image.height));
  for (size_t k = 0; k < n; ++k) {
    const SampleRequest& r = b.requests[k];
    const float time = image.moving ? b.time[k].x : 0.0f;
    const CameraRay ray = camera_ray((float(r.x) + b.pixel[k].x) / float(image.width),
                                     (float(r.y) + b.pixel[k].y) / float(image.height), b.lens[k], time);
    b.starts[k] = {ray.origin, ray.direction, time};
  }
  clock.lap(&PathProfile::rest);
  b.classes.resize(n);
  for (size_t k = 0; k < n; ++k) b.classes[k] = samples.sample_class(uint32_t(k));
  clock.lap(&PathProfile::sampling);
  b.radiance.resize(n);
  trace_paths(view, settings, b.starts, samples, b.radiance, b.paths);
}

// `count_of(i)`: the samples pixel i (row-major) gets.
template <class CountOf>
PassStats render_pixels(const SceneView& view, const Sequence& sequence, const PathSettings& settings, Film& film,
                        SampleLayout layout, ClassSplit classes, PathProfile* profile, CountOf count_of) {
  PassStats stats;
  uint64_t drawn = 0;
  const ImageSampling image{film.width, film.height, layout, view.scene.moving(),
                            view.scene.camera.aperture_radius > 0};
  const int tiles_x = (film.width + tile_size - 1) / tile_size, tiles_y = (film.height + tile_size - 1) / tile_size;
  std::mutex stats_mutex;
  std::vector<NonFiniteSample> bad_all;
  tbb::enumerable_thread_specific<BatchBuffers> buffers;
  std::visit(
      [&](const auto& seq) {
        using S = std::decay_t<decltype(seq)>;
        tbb::parallel_for(0, tiles_x * tiles_y, [&](int tile) {
          set_render_float_modes();
          const int x0 = tile % tiles_x * tile_size, y0 = tile / tiles_x * tile_size;
          const int x1 = std::min(x0 + tile_size, film.width), y1 = std::min(y0 + tile_size, film.height);
          uint64_t non_finite = 0, tile_samples = 0;
          std::vector<NonFiniteSample> bad;
          PixelSampler<S> sampler(seq, layout, image.lens_drawn);
          BatchBuffers& b = buffers.local();
          b.paths.profile = profile ? &b.profile : nullptr;
          // Renders the batch gathered so far and adds it to the film, in request order.
          auto flush = [&] {
            if (b.requests.empty()) return;
            render_batch(view, settings, image, sampler, b);
            for (size_t k = 0; k < b.requests.size(); ++k) {
              const SampleRequest& r = b.requests[k];
              const glm::vec3 l = b.radiance[k];
              if (!PixelSums::accepts(l)) {
                ++non_finite;
                if (bad.size() < max_logged_non_finite) bad.push_back({r.x, r.y, r.index});
                continue;
              }
              const int c = classes == ClassSplit::even_odd ? int(r.index & 1) : b.classes[k];
              film.at(r.x, r.y).add(c, l);
            }
            b.requests.clear();
          };
          for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
              const uint32_t count = count_of(size_t(y) * film.width + x);
              PixelSums& sums = film.at(x, y);
              for (uint32_t i = sums.next; i < sums.next + count; ++i) {
                b.requests.push_back({x, y, i});
                if (b.requests.size() == batch_capacity) flush();
              }
              sums.next += count;
              tile_samples += count;
            }
          flush();
          std::lock_guard lock(stats_mutex);
          stats.non_finite += non_finite;
          drawn += tile_samples;
          bad_all.insert(bad_all.end(), bad.begin(), bad.end());
        });
      },
      sequence);
  // Report in pixel order, whatever order the tiles finished in.
  std::sort(bad_all.begin(), bad_all.end(), [](const auto& a, const auto& b) {
    return std::tie(a.y, a.x, a.index) < std::tie(b.y, b.x, b.index);
  });
  if (bad_all.size() > max_logged_non_finite) bad_all.resize(max_logged_non_finite);
  if (profile)
    for (BatchBuffers& b : buffers) *profile += b.profile;
  stats.first_non_finite = std::move(bad_all);
  stats.samples = drawn;
  return stats;
}

}  // namespace

PassStats render_pass(const SceneView& view, const Sequence& sequence, const PathSettings& settings, Film& film,
                      uint32_t count, SampleLayout layout, ClassSplit classes, PathProfile* profile) {
  return render_pixels(view, sequence, settings, film, layout, classes, profile, [count](size_t) { return count; });
}

PassStats render_pass(const SceneView& view, const Sequence& sequence, const PathSettings& settings, Film& film,
                      std::span<const uint32_t> counts, SampleLayout layout) {
  if (counts.size() != film.pixels.size()) throw std::invalid_argument("render_pass: a count per pixel is needed");
  return render_pixels(view, sequence, settings, film, layout, ClassSplit::sequence, nullptr,
                       [counts](size_t i) { return counts[i]; });
}

glm::vec3 render_sample(const SceneView& view, const Sequence& sequence, const PathSettings& settings,
                        int width, int height, int x, int y, uint32_t index, SampleLayout layout) {
  set_render_float_modes();
  const ImageSampling image{width, height, layout, view.scene.moving(), view.scene.camera.aperture_radius > 0};
  return std::visit(
      [&](const auto& seq) {
        PixelSampler<std::decay_t<decltype(seq)>> sampler(seq, layout, image.lens_drawn);
        BatchBuffers b;
        b.requests = {{x, y, index}};
        render_batch(view, settings, image, sampler, b);
        return b.radiance[0];
      },
      sequence);
}

}  // namespace pmj
