// Lengths and normals that stay right where float's squares overflow or underflow: for
// vectors longer than about 1.8e19 (a triangle's edges' cross product, for edges beyond about
// 4e9) or shorter than about 1e-19. Where the plain formulas hold, these are them, bit for bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/glm.hpp>

namespace pmj {

// The largest coordinate a scene's geometry and camera may have. Embree refuses (and
// Debian's build aborts on) rays whose coordinates pass 1.844e18; this leaves room for the
// offsets rays leave surfaces by.
constexpr float max_coordinate = 1e18f;

inline bool within_scene_bounds(glm::vec3 p) {
  return std::abs(p.x) <= max_coordinate && std::abs(p.y) <= max_coordinate && std::abs(p.z) <= max_coordinate;
}

namespace detail {
inline bool square_is_normal(float squared) { return squared >= std::numeric_limits<float>::min() && std::isfinite(squared); }
inline float largest_component(glm::vec3 v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }
}  // namespace detail

inline float robust_length(glm::vec3 v) {
  const float squared = glm::dot(v, v);
  if (detail::square_is_normal(squared) || (squared == 0 && v == glm::vec3(0.0f))) return std::sqrt(squared);
  const float scale = detail::largest_component(v);
  return std::isfinite(scale) ? scale * glm::length(v / scale) : scale;
}

// v / |v|; zero for the zero vector.
inline glm::vec3 robust_normalize(glm::vec3 v) {
  if (detail::square_is_normal(glm::dot(v, v))) return glm::normalize(v);
  const float scale = detail::largest_component(v);
  if (!(scale > 0) || !std::isfinite(scale)) return glm::vec3(0.0f);
  return glm::normalize(v / scale);
}

// The unit normal of the triangle, on its front side by winding (counter-clockwise); zero
// for a degenerate one.
inline glm::vec3 face_normal(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2) {
  return robust_normalize(glm::cross(p1 - p0, p2 - p0));
}

}  // namespace pmj
