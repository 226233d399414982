#include "render/environment.h"

#include <algorithm>

namespace pmj {

namespace {

constexpr float below_one = 0x1.fffffep-1f;

}  // namespace

glm::vec2 environment_uv(glm::vec3 d, float rotation) {
  // The map turned by `rotation` is read at the direction turned back by it.
  const float c = std::cos(rotation), s = std::sin(rotation);
  const float x = c * d.x - s * d.z, z = s * d.x + c * d.z;
  float u = 0.5f + std::atan2(x, -z) * (0.5f * std::numbers::inv_pi_v<float>);
  float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) * std::numbers::inv_pi_v<float>;
  return {std::clamp(u, 0.0f, below_one), std::clamp(v, 0.0f, below_one)};
}

glm::vec3 environment_direction(glm::vec2 uv, float rotation, float& sin_theta) {
  const float theta = uv.y * std::numbers::pi_v<float>, phi = (uv.x - 0.5f) * 2.0f * std::numbers::pi_v<float>;
  sin_theta = std::sin(theta);
  const float x = sin_theta * std::sin(phi), y = std::cos(theta), z = -sin_theta * std::cos(phi);
  const float c = std::cos(rotation), s = std::sin(rotation);
  return {c * x + s * z, y, -s * x + c * z};
}

glm::vec3 Environment::radiance(glm::vec3 direction) const {
  if (constant()) return texels[0];
  const glm::vec2 uv = environment_uv(direction, rotation);
  const int column = std::min(int(uv.x * float(width)), width - 1), row = std::min(int(uv.y * float(height)), height - 1);
  return texels[size_t(row) * size_t(width) + size_t(column)];
}

}  // namespace pmj
