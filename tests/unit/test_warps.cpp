// The maps the integrator samples directions and lens points with (render/warps.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "render/warps.h"

namespace pmj {
namespace {

// Distance in units in the last place of float, at the exact value's magnitude.
double ulps(float value, double exact) {
  const double ulp = std::max(double(std::nextafter(float(std::abs(exact)), INFINITY) - float(std::abs(exact))),
                              double(std::numeric_limits<float>::denorm_min()));
  return std::abs(double(value) - exact) / ulp;
}

// Cephes gives its sinf and cosf polynomials as within about 1 ulp over [-pi/4, pi/4]; the
// sum of the rounded terms in float adds at most one more.
TEST(SinCosQuarter, WithinTwoUlpOfTheExactValuesOverItsRange) {
  constexpr int steps = 1 << 20;
  constexpr double range = std::numbers::pi / 4;
  double worst_sin = 0, worst_cos = 0;
  for (int i = -steps; i <= steps; ++i) {
    const float x = float(range * i / steps);
    const SinCos v = sin_cos_quarter(x);
    worst_sin = std::max(worst_sin, ulps(v.sin, std::sin(double(x))));
    worst_cos = std::max(worst_cos, ulps(v.cos, std::cos(double(x))));
  }
  EXPECT_LE(worst_sin, 2.0);
  EXPECT_LE(worst_cos, 2.0);
}

// The concentric map keeps the square's rings: radius max(|2u-1|, |2v-1|) exactly, the
// angle the map's, so that the disk's area is the square's and strata stay compact.
TEST(ConcentricDisk, PutsEachRingOfTheSquareOnItsCircle) {
  constexpr int n = 257;  // odd: the centre and the axes are on the grid
  constexpr double quarter_pi = std::numbers::pi / 4;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Point2 u{float(i) / (n - 1), float(j) / (n - 1)};
      const double a = 2.0 * u.x - 1.0, b = 2.0 * u.y - 1.0;
      const double r = std::max(std::abs(a), std::abs(b));
      double phi = 0;
      if (r > 0) phi = std::abs(a) > std::abs(b) ? quarter_pi * b / a : 2 * quarter_pi - quarter_pi * a / b;
      const double sign = r > 0 && (std::abs(a) > std::abs(b) ? a : b) < 0 ? -1.0 : 1.0;
      const glm::vec2 d = concentric_disk(u);
      EXPECT_NEAR(d.x, sign * r * std::cos(phi), 1e-6) << u.x << ' ' << u.y;
      EXPECT_NEAR(d.y, sign * r * std::sin(phi), 1e-6) << u.x << ' ' << u.y;
      const glm::vec3 w = cosine_hemisphere(u);
      EXPECT_NEAR(double(w.x) * w.x + double(w.y) * w.y + double(w.z) * w.z, 1.0, 1e-6);
      EXPECT_GE(w.z, 0.0f);
    }
}

}  // namespace
}  // namespace pmj
