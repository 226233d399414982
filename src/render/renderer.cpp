#include "render/renderer.h"

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <tuple>

#include <pmmintrin.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include "render/sample_radiance.h"
#include "sampling/pixel_sampler.h"

namespace pmj {

// Doing it in every worker also keeps the arithmetic the same on every thread.
void set_render_float_modes() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

namespace {

constexpr int max_logged_non_finite = 8;

// `count_of(i)`: the samples pixel i (row-major) gets.
template <class CountOf>
PassStats render_pixels(const SceneView& view, const Sequence& sequence, const PathSettings& settings, Film& film,
                        SampleLayout layout, ClassSplit classes, CountOf count_of) {
  PassStats stats;
  uint64_t drawn = 0;
  const bool moving = view.scene.moving(), lens_drawn = view.scene.camera.aperture_radius > 0;
  std::mutex stats_mutex;
  std::vector<NonFiniteSample> bad_all;
  std::visit(
      [&](const auto& seq) {
        using S = std::decay_t<decltype(seq)>;
        tbb::parallel_for(
            tbb::blocked_range2d<int>(0, film.height, 16, 0, film.width, 16),
            [&](const tbb::blocked_range2d<int>& tile) {
              set_render_float_modes();
              uint64_t non_finite = 0, tile_samples = 0;
              std::vector<NonFiniteSample> bad;
              PixelSampler<S> samples(seq, layout, lens_drawn);
              for (int y = tile.rows().begin(); y < tile.rows().end(); ++y)
                for (int x = tile.cols().begin(); x < tile.cols().end(); ++x) {
                  const uint32_t count = count_of(size_t(y) * film.width + x);
                  if (count == 0) continue;
                  samples.start_pixel(x, y);
                  PixelSums& sums = film.at(x, y);
                  const uint32_t first = sums.next;
                  sums.next += count;
                  tile_samples += count;
                  for (uint32_t i = first; i < first + count; ++i) {
                    samples.start(i);
                    glm::vec3 l = sample_radiance(view, settings, samples, film.width, film.height, x, y, moving,
                                                  layout.pixel);
                    int c = classes == ClassSplit::even_odd ? int(i & 1) : samples.sample_class();
                    if (!std::isfinite(l.x) || !std::isfinite(l.y) || !std::isfinite(l.z)) {
                      ++non_finite;
                      if (bad.size() < max_logged_non_finite) bad.push_back({x, y, i});
                      continue;
                    }
                    sums.add(c, glm::dvec3(l));
                  }
                }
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
  stats.first_non_finite = std::move(bad_all);
  stats.samples = drawn;
  return stats;
}

}  // namespace

PassStats render_pass(const SceneView& view, const Sequence& sequence, const PathSettings& settings, Film& film,
                      uint32_t count, SampleLayout layout, ClassSplit classes) {
  return render_pixels(view, sequence, settings, film, layout, classes, [count](size_t) { return count; });
}

PassStats render_pass(const SceneView& view, const Sequence& sequence, const PathSettings& settings, Film& film,
                      std::span<const uint32_t> counts, SampleLayout layout) {
  if (counts.size() != film.pixels.size()) throw std::invalid_argument("render_pass: a count per pixel is needed");
  return render_pixels(view, sequence, settings, film, layout, ClassSplit::sequence,
                       [counts](size_t i) { return counts[i]; });
}

glm::vec3 render_sample(const SceneView& view, const Sequence& sequence, const PathSettings& settings,
                        int width, int height, int x, int y, uint32_t index, SampleLayout layout) {
  set_render_float_modes();
  return std::visit(
      [&](const auto& seq) {
        PixelSampler<std::decay_t<decltype(seq)>> samples(seq, layout, view.scene.camera.aperture_radius > 0);
        samples.start_pixel(x, y);
        samples.start(index);
        return sample_radiance(view, settings, samples, width, height, x, y, view.scene.moving(), layout.pixel);
      },
      sequence);
}

}  // namespace pmj
