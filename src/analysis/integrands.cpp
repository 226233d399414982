#include "analysis/integrands.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace pmj {

namespace {

constexpr double pi = std::numbers::pi;

// Integral of exp(-a t^2) over [lo, hi].
double gaussian_integral(double a, double lo, double hi) {
  double s = std::sqrt(a);
  return 0.5 * std::sqrt(pi / a) * (std::erf(hi * s) - std::erf(lo * s));
}

std::vector<Integrand> make_integrands(double edge_degrees) {
  const double angle = edge_degrees * pi / 180.0;
  const double c = std::cos(angle), s = std::sin(angle);
  const double g_quarter = gaussian_integral(1.0, 0.0, 1.0);
  const double g_full = gaussian_integral(8.0, -0.5, 0.5);
  return {
      {"quarterdisk", "x^2+y^2 < 2/pi; quarter of a disk of area pi*(2/pi)/4 = 1/2", 0.5,
       [](double x, double y) { return x * x + y * y < 2.0 / pi ? 1.0 : 0.0; }},
      {"fulldisk", "(x-1/2)^2+(y-1/2)^2 < 1/(2 pi); a disk of area 1/2", 0.5,
       [](double x, double y) {
         double dx = x - 0.5, dy = y - 0.5;
         return dx * dx + dy * dy < 0.5 / pi ? 1.0 : 0.0;
       }},
      {"triangle", "y < x; half of the square", 0.5,
       [](double x, double y) { return y < x ? 1.0 : 0.0; }},
      {"quarterdiskramp",
       "max(0, 1 - sqrt(x^2+y^2)); a quarter of a cone of radius 1 and height 1, volume "
       "(pi/3)/4 = pi/12",
       pi / 12.0, [](double x, double y) { return std::max(0.0, 1.0 - std::hypot(x, y)); }},
      {"fulldiskramp",
       "max(0, 1 - 2 sqrt((x-1/2)^2+(y-1/2)^2)); a cone of radius 1/2 and height 1, volume "
       "pi (1/2)^2 / 3 = pi/12",
       pi / 12.0,
       [](double x, double y) { return std::max(0.0, 1.0 - 2.0 * std::hypot(x - 0.5, y - 0.5)); }},
      {"quartergaussian", "exp(-x^2-y^2); separable: (sqrt(pi)/2 erf(1))^2", g_quarter * g_quarter,
       [](double x, double y) { return std::exp(-x * x - y * y); }},
      {"fullgaussian",
       "exp(-8((x-1/2)^2+(y-1/2)^2)); separable: (sqrt(pi/8) erf(sqrt(2)))^2", g_full * g_full,
       [](double x, double y) {
         double dx = x - 0.5, dy = y - 0.5;
         return std::exp(-8.0 * (dx * dx + dy * dy));
       }},
      {"bilinear", "x y; (1/2)^2", 0.25, [](double x, double y) { return x * y; }},
      {"biquadratic", "x^2 y^2; (1/3)^2", 1.0 / 9.0,
       [](double x, double y) { return x * x * y * y; }},
      {"stepx", "x < 1/pi; a step at a position with no special binary or ternary digits",
       1.0 / pi, [](double x, double) { return x < 1.0 / pi ? 1.0 : 0.0; }},
      {"edge",
       "(x-1/2) cos(a) + (y-1/2) sin(a) < 0 for the angle a of --angle; the line passes "
       "through the centre, so p -> 1-p swaps the two sides: 1/2 for every angle",
       0.5, [c, s](double x, double y) { return (x - 0.5) * c + (y - 0.5) * s < 0.0 ? 1.0 : 0.0; }},
  };
}

}  // namespace

std::vector<Integrand> integrands(double edge_degrees) { return make_integrands(edge_degrees); }

Integrand find_integrand(std::string_view name, double edge_degrees) {
  std::string known;
  for (auto& f : make_integrands(edge_degrees)) {
    if (f.name == name) return f;
    known += (known.empty() ? "" : ", ") + f.name;
  }
  throw std::invalid_argument("unknown function '" + std::string(name) + "' (known: " + known +
                              ")");
}

}  // namespace pmj
