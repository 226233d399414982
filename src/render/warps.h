// Maps from [0,1)^2 to the domains the integrator samples, with their densities.
#pragma once

#include <cmath>
#include <numbers>

#include <glm/glm.hpp>

#include "samplers/point.h"

namespace pmj {

// Shirley-Chiu concentric map onto the unit disk: area-preserving and continuous, so
// strata of the square stay compact on the disk.
inline glm::vec2 concentric_disk(Point2 u) {
  float a = 2.0f * u.x - 1.0f, b = 2.0f * u.y - 1.0f;
  if (a == 0 && b == 0) return {0, 0};
  constexpr float quarter_pi = std::numbers::pi_v<float> / 4;
  if (std::abs(a) > std::abs(b)) return a * glm::vec2(std::cos(quarter_pi * b / a), std::sin(quarter_pi * b / a));
  return b * glm::vec2(std::cos(2 * quarter_pi - quarter_pi * a / b), std::sin(2 * quarter_pi - quarter_pi * a / b));
}

// Cosine-weighted direction about +z (Malley: the disk lifted to the hemisphere);
// density cos(theta) / pi.
inline glm::vec3 cosine_hemisphere(Point2 u) {
  glm::vec2 d = concentric_disk(u);
  return {d.x, d.y, std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y))};
}

// Barycentrics (b1, b2) uniform on a triangle (the square folded along its diagonal,
// which keeps strata compact).
inline glm::vec2 uniform_triangle(Point2 u) {
  if (u.x + u.y > 1.0f) return {1.0f - u.x, 1.0f - u.y};
  return {u.x, u.y};
}

// An orthonormal frame around unit n (Duff et al. 2017).
struct Frame {
  glm::vec3 s, t, n;
  explicit Frame(glm::vec3 normal) : n(normal) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z), b = n.x * n.y * a;
    s = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
    t = {b, sign + n.y * n.y * a, -n.y};
  }
  glm::vec3 to_world(glm::vec3 v) const { return v.x * s + v.y * t + v.z * n; }
  glm::vec3 to_local(glm::vec3 v) const { return {glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)}; }
};

}  // namespace pmj
