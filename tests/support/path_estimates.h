// Estimates of the radiance along a ray from independent randomised-QMC trials of the
// integrator, with their standard errors: what the statistical tests of light transport
// compare with closed forms.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <variant>
#include <vector>

#include "render/integrator.h"
#include "samplers/sequence.h"

namespace pmj::test {

// Sample `index` of pattern (trial, dimension pair): a trial is a domain, as a pixel is for
// the renderer, and path k of a trial's batch is its sample k. The tests' paths scatter once
// (from the floor to a light whose black surface ends them, or to a light at infinity): they
// draw the pairs of their first bounce only, and at() would throw on any other.
template <class S>
class TrialSamples {
 public:
  TrialSamples(const S& sequence, uint64_t trial) {
    for (uint32_t d = 0; d < pair_count(1); ++d) patterns_.push_back(sequence.pattern(trial, d));
  }
  void draw(Dimension dimension, uint32_t bounce, std::span<const uint32_t> paths, std::span<Point2> out) const {
    for (size_t k = 0; k < paths.size(); ++k) out[k] = patterns_.at(pair_index(dimension, bounce)).sample(paths[k]);
  }

 private:
  std::vector<typename S::Pattern> patterns_;
};

struct Estimate {
  double mean, standard_error;
};

// The mean of `trials` trials of `count` samples each, with its standard error from the
// spread of the trial means: the samples of a randomised QMC trial are not independent,
// but the trials are.
inline Estimate estimate_radiance(const SceneView& view, const Sequence& sequence, glm::vec3 origin,
                           glm::vec3 direction, const PathSettings& settings, uint32_t trials,
                           uint32_t count) {
  std::vector<double> means(trials);
  std::visit(
      [&](const auto& seq) {
        const std::vector<PathStart> starts(count, PathStart{origin, direction, 0.0f});
        std::vector<glm::vec3> radiance(count);
        PathBuffers buffers;
        for (uint32_t t = 0; t < trials; ++t) {
          TrialSamples samples(seq, t);
          trace_paths(view, settings, starts, samples, radiance, buffers);
          double sum = 0;
          for (const glm::vec3& l : radiance) sum += l.x;  // grey: any channel
          means[t] = sum / count;
        }
      },
      sequence);
  double s = 0, s2 = 0;
  for (double m : means) s += m, s2 += m * m;
  double mean = s / trials, variance = std::max(0.0, s2 - s * mean) / (trials - 1);
  return {mean, std::sqrt(variance / trials)};
}

}  // namespace pmj::test
