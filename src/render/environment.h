// Light from infinitely far away in every direction: an equirectangular (latitude-longitude)
// image, or one constant radiance. glTF's +y is up. The image's top row looks up (+y), its
// middle row along the horizon, and its centre column toward -z, where a glTF camera looks
// by default, with +x a quarter turn to the right of it: seen from inside, the image is not
// mirrored. A rotation turns the map about +y.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace pmj {

struct Environment {
  std::string description;  // for messages and metadata: the file (with its hash) or the constant
  int width = 1, height = 1;
  std::vector<glm::vec3> texels{glm::vec3(1.0f)};  // radiance, scale applied; row 0 at the top
  float rotation = 0;  // radians about +y, right-handed: a quarter turn takes what lay at +x to -z
  // Light samples by the map's luminance (render/environment_light.h), or, false, uniform
  // over the sphere: what `compare` measures importance sampling's gain against.
  bool importance_sampled = true;

  bool constant() const { return texels.size() == 1; }
  // The texel a direction sees: the map is constant over each texel, as its sampling
  // distribution is, so that importance sampling follows it exactly.
  glm::vec3 radiance(glm::vec3 direction) const;
};

// A unit direction's place in the map, in [0,1)^2 (u along the row, v down from the top),
// and back; sin_theta is the sine of the direction's angle from +y, the Jacobian's factor
// (dω = 2π² sinθ du dv).
glm::vec2 environment_uv(glm::vec3 direction, float rotation);
glm::vec3 environment_direction(glm::vec2 uv, float rotation, float& sin_theta);

}  // namespace pmj
