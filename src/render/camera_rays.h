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

// (sx, sy) in [0,1)^2 over the image, y down; `lens` is used only with an aperture; `time`
// (normalised over the shutter) only by a moving camera.
inline CameraRay camera_ray(const Camera& camera, float aspect, float sx, float sy, Point2 lens, float time = 0.0f) {
  float tan_half = std::tan(0.5f * camera.yfov);
  glm::vec3 d((2.0f * sx - 1.0f) * tan_half * aspect, (1.0f - 2.0f * sy) * tan_half, -1.0f);
  glm::vec3 o(0.0f);
  if (camera.aperture_radius > 0) {
    // Every ray through the lens meets the pinhole ray on the plane z = -focus_distance.
    glm::vec3 focus = d * camera.focus_distance;
    glm::vec2 l = camera.aperture_radius * concentric_disk(lens);
    o = glm::vec3(l, 0.0f);
    d = focus - o;
  }
  glm::mat4 to_world = camera.frame(time);
  return {glm::vec3(to_world * glm::vec4(o, 1.0f)), glm::normalize(glm::vec3(to_world * glm::vec4(d, 0.0f)))};
}

}  // namespace pmj
