// Sampling the environment: by its image's luminance times sin(theta), a piecewise-constant
// distribution over the map's texels (by rows, then columns within the row) drawn from the
// light point's 2D sample, so that a sequence's stratification reaches the map; a constant
// environment, or one not importance-sampled, uniformly over the sphere (an equal-area map of
// the square).
#pragma once

#include <optional>

#include <glm/glm.hpp>

#include "render/distribution.h"
#include "render/environment.h"
#include "samplers/point.h"

namespace pmj {

class EnvironmentLight {
 public:
  explicit EnvironmentLight(const Environment& environment);

  struct Sample {
    glm::vec3 direction;  // unit, toward the environment
    glm::vec3 radiance;   // arriving from it
    float pdf;            // solid angle; 0 where the map's distribution cannot place it
  };
  Sample sample(Point2 u) const;
  float pdf(glm::vec3 direction) const;
  // The integral over the sphere of the luminance (Rec. 709) arriving from each direction.
  double luminance_integral() const { return luminance_integral_; }

 private:
  const Environment& environment_;
  std::optional<Distribution2D> distribution_;  // none: uniform over the sphere
  double luminance_integral_;
};

// Rec. 709 luminance of linear RGB: how lights are weighed against each other.
inline double luminance(glm::vec3 c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

}  // namespace pmj
