// The two-class split: exact halves, and the stratification each class keeps.
#include <gtest/gtest.h>

#include <cstdlib>

#include "support/sequence_sampling.h"
#include "support/stratification.h"

namespace pmj {
namespace {

using test::classes;
using test::each_cell_holds;
using test::samples;

struct ClassPattern {
  uint64_t domain;
  uint32_t dimension;
  uint32_t first;  // a block start: 0 for a prefix
};
constexpr ClassPattern class_patterns[] = {{0, 0, 0}, {5, 3, 0}, {77, 40, 0}, {5, 3, 1u << 12}};

// Points of class c among samples [first, first + n).
std::vector<Point2> class_points(const Sequence& seq, const ClassPattern& p, uint32_t n, int c) {
  auto points = samples(seq, p.domain, p.dimension, n, p.first);
  auto labels = classes(seq, p.domain, p.dimension, n, p.first);
  std::vector<Point2> chosen;
  for (uint32_t i = 0; i < n; ++i)
    if (labels[i] == c) chosen.push_back(points[i]);
  return chosen;
}

class EverySequenceClasses : public testing::TestWithParam<std::string> {};

// From 4 samples on, every aligned block of 4 (and so every prefix of a multiple of 4
// samples) holds two samples of each class.
TEST_P(EverySequenceClasses, EveryBlockOfFourSplitsEvenly) {
  Sequence seq = make_sequence(GetParam(), 2);
  for (const auto& p : class_patterns) {
    auto labels = classes(seq, p.domain, p.dimension, 1u << 14, p.first);
    for (size_t start = 0; start < labels.size(); start += 4)
      ASSERT_EQ(labels[start] + labels[start + 1] + labels[start + 2] + labels[start + 3], 2)
          << "block at " << start;
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EverySequenceClasses,
                         testing::ValuesIn(test::all_sequence_names()), [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// For a class of 2^k samples (among the first 2^(k+1)), whether it has one point in each
// cell of the 2^a x 2^(k-a) grid, checked for both classes of several prefixes and blocks.
bool class_stratified(const Sequence& seq, int k, int a) {
  for (const auto& p : class_patterns)
    for (int c = 0; c < 2; ++c) {
      auto points = class_points(seq, p, 2u << k, c);
      if (points.size() != (1u << k) || !each_cell_holds(points, 1u << a, 1u << (k - a), 1))
        return false;
    }
  return true;
}

// With the paper's class rule, each pmj02 class of 2^k points is stratified in exactly the
// grids 2^a x 2^b (a + b = k) with a - b not divisible by 3: a fixed, symmetric subset.
TEST(Pmj02Classes, StratifiedExactlyWhereTheRulePredicts) {
  Sequence pmj02 = make_sequence("pmj02", 8);
  for (int k = 1; k <= 11; ++k)
    for (int a = 0; a <= k; ++a) {
      bool predicted = (a - (k - a)) % 3 != 0;
      EXPECT_EQ(class_stratified(pmj02, k, a), predicted)
          << "class of " << (1 << k) << " in " << (1 << a) << "x" << (1 << (k - a));
    }
}

TEST(Pmj02Classes, TheFiguresOfTheIssue) {
  Sequence pmj02 = make_sequence("pmj02", 8);
  // 16 points per class: 16x1, 8x2, 2x8, 1x16 but not 4x4.
  for (int a : {4, 3, 1, 0}) EXPECT_TRUE(class_stratified(pmj02, 4, a)) << a;
  EXPECT_FALSE(class_stratified(pmj02, 4, 2));
  // 64 points per class: 32x2, 16x4, 4x16, 2x32 but not 64x1, 8x8, 1x64.
  for (int a : {5, 4, 2, 1}) EXPECT_TRUE(class_stratified(pmj02, 6, a)) << a;
  for (int a : {6, 3, 0}) EXPECT_FALSE(class_stratified(pmj02, 6, a)) << a;
}

// The same rule on Sobol' order keeps only the x-heavy grids: 2^(k-1) x 2 always and
// 2^k x 1 for odd k. The rule fits pmj02's order, not Sobol's.
TEST(SobolClasses, OnlyTheXHeavyGridsSurvive) {
  Sequence sobol = make_sequence("sobol-owen", 8);
  for (int k = 1; k <= 11; ++k)
    for (int a = 0; a <= k; ++a) {
      bool predicted = a == k - 1 || (a == k && k % 2 == 1);
      EXPECT_EQ(class_stratified(sobol, k, a), predicted)
          << "class of " << (1 << k) << " in " << (1 << a) << "x" << (1 << (k - a));
    }
}

// pj and pmj classes: stratified in the elementary grids next to the square, those with
// |a - b| in {1, 2}; at 4^(k+1) samples each class has two points in every 2^k x 2^k square.
TEST(ProgressiveJitteredClasses, NearSquareGridsAndTwoPerSquare) {
  for (const char* name : {"pj", "pmj"}) {
    Sequence seq = make_sequence(name, 8);
    for (int k = 1; k <= 11; ++k)
      for (int a = 0; a <= k; ++a) {
        int d = std::abs(2 * a - k);
        if (d == 1 || d == 2) {
          EXPECT_TRUE(class_stratified(seq, k, a))
              << name << ": class of " << (1 << k) << " in " << (1 << a) << "x" << (1 << (k - a));
        }
      }
    for (int k = 0; k <= 6; ++k)
      for (const auto& p : class_patterns)
        for (int c = 0; c < 2; ++c)
          EXPECT_TRUE(each_cell_holds(class_points(seq, p, 4u << (2 * k), c), 1u << k, 1u << k, 2))
              << name << ": " << (4u << (2 * k)) << " samples";
  }
}

}  // namespace
}  // namespace pmj
