// Uniform sampling of the solid angle a triangle subtends (Arvo, "Stratified sampling of
// spherical triangles", 1995), in double precision: the formulas subtract nearly equal
// quantities when the triangle is small.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/glm.hpp>

#include "samplers/point.h"

namespace pmj {

// The component of v orthogonal to unit u, normalised.
inline glm::dvec3 orthogonal_direction(glm::dvec3 v, glm::dvec3 u) { return glm::normalize(v - glm::dot(v, u) * u); }

// The spherical triangle of unit vertices a, b, c: its area (the solid angle, by Van Oosterom
// and Strackee's formula, one arctangent) and the cosine and sine of its angle at a, which
// the sampling needs.
struct SphericalTriangle {
  glm::dvec3 a, b, c;
  double area, cos_alpha, sin_alpha;
};

// The solid angle alone.
inline double spherical_triangle_area(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  return 2 * std::atan2(std::abs(glm::dot(a, glm::cross(b, c))), 1 + glm::dot(a, b) + glm::dot(b, c) + glm::dot(c, a));
}

// `area`: spherical_triangle_area(a, b, c), if known.
inline SphericalTriangle spherical_triangle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, double area = -1) {
  if (area < 0) area = spherical_triangle_area(a, b, c);
  // The angle at a is the one between the planes of its two sides.
  const glm::dvec3 ab = glm::cross(a, b), ac = glm::cross(a, c);
  const double norms = glm::length(ab) * glm::length(ac);
  return {a, b, c, area, glm::dot(ab, ac) / norms, glm::length(glm::cross(ab, ac)) / norms};
}

// The direction for u in [0,1)^2, uniform over the triangle's solid angle: u.x sweeps the
// area from side ab to side ac, u.y runs along the arc from b. Continuous in u, so strata
// of the square stay compact on the sphere.
inline glm::dvec3 sample_spherical_triangle(const SphericalTriangle& t, Point2 u) {
  // The sub-triangle a, b, c' of area u.x times the whole, with c' on the arc ac; d is that
  // area less the angle alpha.
  const double area = u.x * t.area, sin_area = std::sin(area), cos_area = std::cos(area);
  const double sin_d = sin_area * t.cos_alpha - cos_area * t.sin_alpha;
  const double cos_d = cos_area * t.cos_alpha + sin_area * t.sin_alpha;
  const double p = cos_d - t.cos_alpha, q = sin_d + t.sin_alpha * glm::dot(t.a, t.b);
  // The cosine of the arc from a to c'.
  const double cos_ac =
      std::clamp(((q * cos_d - p * sin_d) * t.cos_alpha - q) / ((q * sin_d + p * cos_d) * t.sin_alpha), -1.0, 1.0);
  const glm::dvec3 c_prime = cos_ac * t.a + std::sqrt(1 - cos_ac * cos_ac) * orthogonal_direction(t.c, t.a);
  // Along the arc from b to c', uniform in area.
  const double z = 1 - u.y * (1 - glm::dot(c_prime, t.b));
  return z * t.b + std::sqrt(std::max(0.0, 1 - z * z)) * orthogonal_direction(c_prime, t.b);
}

}  // namespace pmj
