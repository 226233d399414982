// Maps from [0,1)^2 to the domains the integrator samples, with their densities.
#pragma once

#include <cmath>
#include <numbers>

#include <glm/glm.hpp>

#include "samplers/point.h"

namespace pmj {

// sin x and cos x for |x| <= pi/4, by Cephes' minimax polynomials of sinf and cosf (within
// 2 ulp of the exact values there: tests/unit/test_warps.cpp): a few products and sums that
// SIMD lanes (render/scatter.cpp) repeat operation for operation, where libm's sincosf is a
// call per sample.
// Their coefficients, highest power first: sin x = x + x z P(z), cos x = (1 - z/2) + z^2 Q(z)
// for z = x^2.
inline constexpr float sin_coefficients[] = {-1.9515295891e-4f, 8.3321608736e-3f, -1.6666654611e-1f};
inline constexpr float cos_coefficients[] = {2.443315711809948e-5f, -1.388731625493765e-3f, 4.166664568298827e-2f};
struct SinCos {
  float sin, cos;
};
inline SinCos sin_cos_quarter(float x) {
  constexpr auto& p = sin_coefficients;
  constexpr auto& q = cos_coefficients;
  const float z = x * x;
  const float s = x + x * z * ((p[0] * z + p[1]) * z + p[2]);
  const float c = (1.0f - 0.5f * z) + z * z * ((q[0] * z + q[1]) * z + q[2]);
  return {s, c};
}

// Shirley-Chiu concentric map onto the unit disk: area-preserving and continuous, so
// strata of the square stay compact on the disk. The angle is pi/4 (b / a) from the x axis
// where |a| > |b|, else pi/2 - pi/4 (a / b), whose cosine and sine are the sine and cosine of
// pi/4 (a / b).
inline glm::vec2 concentric_disk(Point2 u) {
  const float a = 2.0f * u.x - 1.0f, b = 2.0f * u.y - 1.0f;
  if (a == 0 && b == 0) return {0, 0};
  constexpr float quarter_pi = std::numbers::pi_v<float> / 4;
  if (std::abs(a) > std::abs(b)) {
    const SinCos angle = sin_cos_quarter(quarter_pi * (b / a));
    return {a * angle.cos, a * angle.sin};
  }
  const SinCos angle = sin_cos_quarter(quarter_pi * (a / b));
  return {b * angle.sin, b * angle.cos};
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
