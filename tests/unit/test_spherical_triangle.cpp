// Arvo's uniform sampling of a spherical triangle: the area, the uniform density, and that
// every direction lands in the triangle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "render/spherical_triangle.h"

namespace pmj {
namespace {

// The solid angle of a triangle seen from the origin by Girard's theorem, the sum of its
// angles less pi, independent of the formula the sampler uses (not for degenerate triangles).
double girard_area(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  auto angle = [](glm::dvec3 u, glm::dvec3 v) { return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v)); };
  return angle(glm::cross(a, b), glm::cross(a, c)) + angle(glm::cross(b, c), glm::cross(b, a)) +
         angle(glm::cross(c, a), glm::cross(c, b)) - std::numbers::pi;
}

struct Case {
  glm::dvec3 a, b, c;
};

// Seen from the origin: large and close, small and far, long and thin, and 5.5 sr of the
// hemisphere's 2 pi.
const std::vector<Case> cases{
    {{-1, 1, -1}, {1, 1, -1}, {0, 1, 1}},
    {{10, 20, 30}, {10.2, 20, 30}, {10, 20.1, 30.1}},
    {{-3, 0.2, 1}, {3, 0.2, 1}, {0, 0.25, 1}},
    {{-50, 5, -50}, {50, 5, -50}, {0, 5, 80}},
};
// Nearly the whole hemisphere, where the cells near the horizon are too distorted for the
// test of equal areas (it converges, as the second power of the cell size, only past 512
// cells a side): 6.28 and 6.13 sr.
const std::vector<Case> near_hemisphere{
    {{-50, 0.05, -50}, {50, 0.05, -50}, {0, 0.05, 80}},
    {{-50, 1, -50}, {50, 1, -50}, {0, 1, 80}},
};

SphericalTriangle triangle(const Case& t) {
  return spherical_triangle(glm::normalize(t.a), glm::normalize(t.b), glm::normalize(t.c));
}

// The same by Van Oosterom and Strackee's formula, which holds for degenerate triangles too.
double solid_angle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  a = glm::normalize(a), b = glm::normalize(b), c = glm::normalize(c);
  return 2 * std::atan2(std::abs(glm::dot(a, glm::cross(b, c))), 1 + glm::dot(a, b) + glm::dot(b, c) + glm::dot(c, a));
}

TEST(SphericalTriangle, AreaIsTheSolidAngle) {
  auto unit = [](glm::dvec3 v) { return glm::normalize(v); };
  for (const auto* set : {&cases, &near_hemisphere})
    for (const Case& t : *set) EXPECT_NEAR(triangle(t).area / girard_area(unit(t.a), unit(t.b), unit(t.c)), 1.0, 1e-9);
}

// The square's cells map to equal solid angles: each of 128 x 128 cells, its image taken as
// the spherical quadrilateral of its corners' images, holds area / 128^2 up to the cells'
// curvature, which falls as the second power of the cell size (measured on the 5.5 sr
// case: 9.3%, 2.8% and under 1% at 32, 64 and 128 cells a side).
TEST(SphericalTriangle, MapsEqualCellsToEqualSolidAngles) {
  constexpr int cells = 128;
  for (const Case& t : cases) {
    const SphericalTriangle s = triangle(t);
    auto at = [&](int i, int j) { return sample_spherical_triangle(s, {float(i) / cells, float(j) / cells}); };
    double worst = 0;
    for (int i = 0; i < cells; ++i)
      for (int j = 0; j < cells; ++j) {
        const glm::dvec3 p00 = at(i, j), p10 = at(i + 1, j), p01 = at(i, j + 1), p11 = at(i + 1, j + 1);
        const double cell = solid_angle(p00, p10, p11) + solid_angle(p00, p11, p01);
        worst = std::max(worst, std::abs(cell * cells * cells / s.area - 1));
      }
    EXPECT_LT(worst, 0.01) << t.a.y << " area " << s.area;
  }
}

// Every direction meets the triangle: its barycentrics, from the ray's hit on the plane, are
// all non-negative (up to rounding).
TEST(SphericalTriangle, EveryDirectionLandsInTheTriangle) {
  std::vector<Case> all = cases;
  all.insert(all.end(), near_hemisphere.begin(), near_hemisphere.end());
  for (const Case& t : all) {
    const SphericalTriangle s = triangle(t);
    const glm::dvec3 n = glm::cross(t.b - t.a, t.c - t.a);
    for (int i = 0; i < 128; ++i)
      for (int j = 0; j < 128; ++j) {
        const glm::dvec3 d = sample_spherical_triangle(s, {(i + 0.5f) / 128, (j + 0.5f) / 128});
        const glm::dvec3 p = glm::dot(t.a, n) / glm::dot(d, n) * d;
        const double area = glm::length(n);
        const double wa = glm::dot(glm::cross(t.b - p, t.c - p), n) / (area * area);
        const double wb = glm::dot(glm::cross(t.c - p, t.a - p), n) / (area * area);
        ASSERT_GT(wa, -1e-9);
        ASSERT_GT(wb, -1e-9);
        ASSERT_GT(1 - wa - wb, -1e-9);
      }
  }
}

}  // namespace
}  // namespace pmj
