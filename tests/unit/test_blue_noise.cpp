// The blue-noise sequences: their gain in spacing over the sequences they refine, the
// stratification their tables keep, and that a pattern is a rigid motion of a table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "samplers/progressive_jittered.h"
#include "support/sequence_sampling.h"
#include "support/stratification.h"

namespace pmj {
namespace {

using test::each_cell_holds;
using test::is_02_net;
using test::samples;

// The smallest toroidal distance between two of the points, times sqrt(n). Differences are
// folded by hand in double: an abs() that resolved to int abs(int) would truncate every
// offset to 0 and make any set look perfectly spaced or perfectly clumped. Points are
// bucketed in a grid of cells about as wide as their spacing, and each is compared with the
// 3x3 cells around it; a set whose closest pair is farther apart than a cell is searched in
// full.
double normalised_minimum_distance(const std::vector<Point2>& points) {
  auto distance_squared = [](const Point2& p, const Point2& q) {
    double dx = double(p.x) - double(q.x), dy = double(p.y) - double(q.y);
    dx = dx < 0 ? -dx : dx, dy = dy < 0 ? -dy : dy;
    dx = std::min(dx, 1 - dx), dy = std::min(dy, 1 - dy);
    return dx * dx + dy * dy;
  };
  const int cells = std::max(1, int(std::sqrt(double(points.size()))));
  std::vector<std::vector<uint32_t>> grid(size_t(cells) * cells);
  auto cell = [&](float v) { return std::min(cells - 1, int(double(v) * cells)); };
  for (uint32_t i = 0; i < points.size(); ++i)
    grid[size_t(cell(points[i].y)) * cells + cell(points[i].x)].push_back(i);
  double best = 2;
  for (uint32_t i = 0; i < points.size(); ++i) {
    int cx = cell(points[i].x), cy = cell(points[i].y);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        for (uint32_t j : grid[size_t((cy + dy + cells) % cells) * cells + (cx + dx + cells) % cells])
          if (j != i) best = std::min(best, distance_squared(points[i], points[j]));
  }
  if (best > 1.0 / (double(cells) * cells))
    for (size_t i = 0; i < points.size(); ++i)
      for (size_t j = i + 1; j < points.size(); ++j)
        best = std::min(best, distance_squared(points[i], points[j]));
  return std::sqrt(best * double(points.size()));
}

struct MeanAndError {
  double mean, standard_error;
};

template <class Points>
MeanAndError mean_over(uint32_t trials, Points points_of_trial) {
  double sum = 0, sum_squares = 0;
  for (uint32_t t = 0; t < trials; ++t) {
    double d = normalised_minimum_distance(points_of_trial(t));
    sum += d, sum_squares += d * d;
  }
  double mean = sum / trials;
  return {mean, std::sqrt((sum_squares - trials * mean * mean) / (trials - 1) / trials)};
}

// The measure: the minimum toroidal distance of 1024 points times sqrt(n), averaged
// over independent sets, larger for each blue-noise construction than for its base sequence
// by more than four standard errors of the difference. The blue-noise sets come from the
// generator with fresh seeds: patterns of one kind share a few tables, and a pattern's
// symmetry and rotation keep its distances (APatternIsARigidMotionOfATable). The base
// sequences' patterns are Owen-scrambled, hence independent. 400 sets: pmj02bn's gain,
// about 0.02, is then eight standard errors.
TEST(BlueNoise, SpacesPointsFartherThanItsBaseSequence) {
  constexpr uint32_t sets = 400, n = 1024;
  const std::pair<Jitter, const char*> pairs[] = {
      {Jitter::pjbn, "pj"}, {Jitter::pmjbn, "pmj"}, {Jitter::pmj02bn, "pmj02"}};
  for (auto [kind, base] : pairs) {
    MeanAndError b = mean_over(sets, [&](uint32_t t) {
      std::vector<Point2> points;
      for (auto [x, y] : generate_progressive_jittered(kind, n, 1000 + t))
        points.push_back({to_unit_float(x), to_unit_float(y)});
      return points;
    });
    Sequence base_sequence = make_sequence(base, 17);
    MeanAndError r = mean_over(sets, [&](uint32_t t) { return samples(base_sequence, t, 0, n); });
    double se = std::hypot(b.standard_error, r.standard_error);
    std::string name(jitter_kind(kind).name);
    EXPECT_GT(b.mean - r.mean, 4 * se) << name << " " << b.mean << " against " << base << " " << r.mean;
    RecordProperty(name, std::to_string(b.mean));
    RecordProperty(base, std::to_string(r.mean));
  }
}

std::vector<Point2> table_points(Jitter kind, uint32_t table, uint32_t count) {
  const FixedPoint2* t = JitterTables::get(kind).table(table);
  std::vector<Point2> points;
  for (uint32_t i = 0; i < count; ++i) points.push_back({to_unit_float(t[i][0]), to_unit_float(t[i][1])});
  return points;
}

// Every power-of-two prefix of every pmj02bn table is a (0,m,2)-net, and each class of it is
// stratified in the grids where pmj02's classes are (see test_classes.cpp).
TEST(Pmj02bn, EveryPrefixIsANetAndItsClassesAreStratifiedAsPmj02s) {
  const auto& tables = JitterTables::get(Jitter::pmj02bn);
  for (uint32_t t = 0; t < tables.count(); ++t) {
    auto points = table_points(Jitter::pmj02bn, t, tables.size());
    for (uint32_t n = 1; n <= tables.size(); n *= 2) {
      ASSERT_TRUE(is_02_net(std::span(points).first(n))) << "table " << t << ", prefix " << n;
      int k = std::countr_zero(n) - 1;  // a class holds 2^k points
      for (int c = 0; c < 2 && k >= 0; ++c) {
        std::vector<Point2> cls;
        for (uint32_t i = 0; i < n; ++i)
          if (index_class(i) == c) cls.push_back(points[i]);
        for (int a = 0; a <= k; ++a) {
          if ((a - (k - a)) % 3 == 0) continue;
          ASSERT_TRUE(each_cell_holds(cls, 1u << a, 1u << (k - a), 1))
              << "table " << t << ", class " << c << " of " << n << " in " << (1 << a) << "x"
              << (1 << (k - a));
        }
      }
    }
  }
}

// The pj and pmj refinements keep their base's stratification (see test_stratification.cpp):
// pj one point per cell of the square grid at 4^k, pmj the 1D strata of every prefix too.
TEST(BlueNoise, PjbnAndPmjbnTablesKeepTheirBasesStrata) {
  for (Jitter kind : {Jitter::pjbn, Jitter::pmjbn}) {
    const auto& tables = JitterTables::get(kind);
    for (uint32_t t = 0; t < tables.count(); t += 7) {
      auto points = table_points(kind, t, tables.size());
      for (uint32_t k = 0; (1u << (2 * k)) <= tables.size(); ++k) {
        uint32_t n = 1u << (2 * k);
        EXPECT_TRUE(each_cell_holds(std::span(points).first(n), 1u << k, 1u << k, 1))
            << jitter_kind(kind).name << " table " << t << ", " << n;
      }
      if (kind == Jitter::pmjbn)
        for (uint32_t n = 1; n <= tables.size(); n *= 2) {
          EXPECT_TRUE(each_cell_holds(std::span(points).first(n), n, 1, 1)) << t << ", " << n;
          EXPECT_TRUE(each_cell_holds(std::span(points).first(n), 1, n, 1)) << t << ", " << n;
        }
    }
  }
}

// 32-bit fixed point of a float in [0, 1), exact for the 24-bit values the sequences return.
uint32_t fixed(float v) { return uint32_t(double(v) * 0x1p32); }

// Whether the two point sets are the same within `tolerance` (in units of 2^-32) per
// coordinate, matching each point of `a` to its own point of `b`.
bool same_sets(std::vector<FixedPoint2> a, std::vector<FixedPoint2> b, uint32_t tolerance) {
  if (a.size() != b.size()) return false;
  std::sort(b.begin(), b.end());
  std::vector<bool> used(b.size(), false);
  for (const auto& p : a) {
    auto first = std::lower_bound(b.begin(), b.end(), FixedPoint2{p[0] - std::min(p[0], tolerance), 0});
    bool found = false;
    for (auto it = first; it != b.end() && (*it)[0] <= p[0] + tolerance && !found; ++it) {
      size_t k = size_t(it - b.begin());
      uint32_t dy = p[1] > (*it)[1] ? p[1] - (*it)[1] : (*it)[1] - p[1];
      if (!used[k] && dy <= tolerance) used[k] = found = true;
    }
    if (!found) return false;
  }
  return true;
}

// A pattern's every power-of-two prefix is, as a set, the same prefix of one table under one
// symmetry of the square and one rotation of the torus: the table's nets move rigidly with it.
TEST(BlueNoise, APatternIsARigidMotionOfATable) {
  constexpr uint32_t n = 1024;
  for (Jitter kind : {Jitter::pjbn, Jitter::pmjbn, Jitter::pmj02bn}) {
    Sequence seq = make_sequence(std::string(jitter_kind(kind).name), 3);
    const auto& tables = JitterTables::get(kind);
    for (uint64_t domain : {0u, 9u})
      for (uint32_t dimension : {0u, 2u}) {
        std::vector<FixedPoint2> pattern;
        for (const Point2& p : samples(seq, domain, dimension, n))
          pattern.push_back({fixed(p.x), fixed(p.y)});
        int matches = 0;
        for (uint32_t t = 0; t < tables.count(); ++t)
          for (int symmetry = 0; symmetry < 8; ++symmetry) {
            std::vector<FixedPoint2> moved;
            for (uint32_t i = 0; i < n; ++i) {
              FixedPoint2 p = tables.table(t)[i];
              if (symmetry & 1) std::swap(p[0], p[1]);
              if (symmetry & 2) p[0] = ~p[0];
              if (symmetry & 4) p[1] = ~p[1];
              moved.push_back(p);
            }
            // Sample 0 is table point 0 in every dimension pair: it gives the rotation, up to
            // the 8 bits the float conversion drops.
            uint32_t ox = pattern[0][0] - moved[0][0], oy = pattern[0][1] - moved[0][1];
            for (auto& p : moved) p = {p[0] + ox, p[1] + oy};
            matches += same_sets(moved, pattern, 1024);
          }
        EXPECT_EQ(matches, 1) << jitter_kind(kind).name << " domain " << domain << " dimension "
                              << dimension;
      }
  }
}

}  // namespace
}  // namespace pmj
