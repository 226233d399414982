// Primary rays of the thin-lens camera for a point on the image.
#pragma once

#include <cmath>

#include <glm/glm.hpp>

#include "render/scene.h"
#include "render/warps.h"

namespace pmj {

struct CameraRay {
  glm::vec3 origin, direction;
};

// The rays of one camera into an image of the given aspect (width over height), with what
// every ray shares worked out once.
class CameraRays {
 public:
  CameraRays(const Camera& camera, float aspect)
      : camera_(camera), aspect_(aspect), tan_half_(std::tan(0.5f * camera.yfov)) {}

  // (sx, sy) in [0,1)^2 over the image, y down; `lens` is used only with an aperture; `time`
  // (normalised over the shutter) only by a moving camera.
  CameraRay operator()(float sx, float sy, Point2 lens, float time = 0.0f) const {
    glm::vec3 d((2.0f * sx - 1.0f) * tan_half_ * aspect_, (1.0f - 2.0f * sy) * tan_half_, -1.0f);
    glm::vec3 o(0.0f);
    if (camera_.aperture_radius > 0) {
      // Every ray through the lens meets the pinhole ray on the plane z = -focus_distance.
      glm::vec3 focus = d * camera_.focus_distance;
      glm::vec2 l = camera_.aperture_radius * concentric_disk(lens);
      o = glm::vec3(l, 0.0f);
      d = focus - o;
    }
    const glm::mat4 to_world = camera_.frame(time);
    return {glm::vec3(to_world * glm::vec4(o, 1.0f)), glm::normalize(glm::vec3(to_world * glm::vec4(d, 0.0f)))};
  }

 private:
  const Camera& camera_;
  float aspect_, tan_half_;
};

}  // namespace pmj
