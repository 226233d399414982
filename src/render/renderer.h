// Rendering passes: a pixel receives the next samples of its own patterns. A sample is a
// pure function of (scene, sequence, seed, pixel, index), and each pixel adds its samples
// in index order, so the image does not depend on the thread count or the pass structure.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "film/film.h"
#include "render/integrator.h"
#include "samplers/sequence.h"
#include "sampling/sample_layout.h"

namespace pmj {

struct NonFiniteSample {
  int x, y;
  uint32_t index;
};

struct PassStats {
  uint64_t samples = 0;
  uint64_t non_finite = 0;  // samples dropped: non-finite, or beyond the film's range (film.h)
  std::vector<NonFiniteSample> first_non_finite;  // the first few, in pixel order
};

// Which class a sample joins: its pixel pattern's (the sequence's rule), or, to measure
// what that rule is worth, the parity of its index.
enum class ClassSplit { sequence, even_odd };

// Adds `count` samples to every pixel of `film`, each continuing its own index: pixel p
// gets samples [p.next, p.next + count).
// With `profile`, the time the pass's paths spend in Embree, drawing samples and in the rest
// is added to it, summed over the threads.
PassStats render_pass(const SceneView& view, const Sequence& sequence, const PathSettings& settings,
                      Film& film, uint32_t count, SampleLayout layout = {},
                      ClassSplit classes = ClassSplit::sequence, PathProfile* profile = nullptr);

// The same with a count per pixel (row-major; 0 leaves a pixel alone): adaptive sampling.
PassStats render_pass(const SceneView& view, const Sequence& sequence, const PathSettings& settings,
                      Film& film, std::span<const uint32_t> counts, SampleLayout layout = {});

// Flush-to-zero and denormals-are-zero, as Embree wants them in every thread that traces
// (render_pass sets them in its workers; call it in any other tracing thread).
void set_render_float_modes();

// One sample, for --debug-sample: the radiance of pixel (x, y)'s sample `index`.
glm::vec3 render_sample(const SceneView& view, const Sequence& sequence, const PathSettings& settings,
                        int width, int height, int x, int y, uint32_t index,
                        SampleLayout layout = {});

}  // namespace pmj
