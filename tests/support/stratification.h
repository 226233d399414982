// Counting points in the cells of grids on [0,1)^2, for the stratification tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "samplers/point.h"

namespace pmj::test {

// Points per cell of the grid with `nx` columns and `ny` rows.
inline std::vector<uint32_t> cell_counts(std::span<const Point2> points, uint32_t nx,
                                         uint32_t ny) {
  std::vector<uint32_t> counts(size_t(nx) * ny, 0);
  for (const Point2& p : points) {
    // Products with powers of two and with small integers are exact in double.
    auto cx = uint32_t(std::floor(double(p.x) * nx)), cy = uint32_t(std::floor(double(p.y) * ny));
    ++counts[size_t(cy) * nx + cx];
  }
  return counts;
}

// Every cell of the nx x ny grid holds exactly `per_cell` points.
inline bool each_cell_holds(std::span<const Point2> points, uint32_t nx, uint32_t ny,
                            uint32_t per_cell) {
  for (uint32_t c : cell_counts(points, nx, ny))
    if (c != per_cell) return false;
  return true;
}

// The 2^m points form a (0,m,2)-net in base 2: one point in every elementary interval of
// area 2^-m (the grids 2^a x 2^(m-a)).
inline bool is_02_net(std::span<const Point2> points) {
  int m = std::countr_zero(points.size());
  for (int a = 0; a <= m; ++a)
    if (!each_cell_holds(points, 1u << a, 1u << (m - a), 1)) return false;
  return true;
}

}  // namespace pmj::test
