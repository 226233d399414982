// Test functions on [0,1)^2 with known integrals, as in the PMJ paper's and funcsamp2D's
// experiments: discontinuous (disks, triangle, step, edge), continuous with kinks (cones)
// and smooth (Gaussians, polynomials).
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace pmj {

struct Integrand {
  std::string name;
  std::string description;  // the formula, and where the reference comes from
  double reference;
  std::function<double(double x, double y)> f;
};

// The catalogue; `edge_degrees` sets the angle of the `edge` function's line.
std::vector<Integrand> integrands(double edge_degrees = 30.0);

// Throws std::invalid_argument naming the known functions.
Integrand find_integrand(std::string_view name, double edge_degrees = 30.0);

}  // namespace pmj
