// Stratification of every power-of-two prefix and block, sequence by sequence.
#include <gtest/gtest.h>

#include <span>

#include "support/sequence_sampling.h"
#include "support/stratification.h"

namespace pmj {
namespace {

using test::each_cell_holds;
using test::is_02_net;
using test::samples;

struct PatternCase {
  uint64_t seed, domain;
  uint32_t dimension;
};
constexpr PatternCase net_patterns[] = {{1, 0, 0}, {2, 12345, 7}, {3, 1u << 30, 40}};

class DigitalNet : public testing::TestWithParam<std::string> {};

// Every prefix of 2^m samples, m <= 20, is a (0,m,2)-net.
TEST_P(DigitalNet, EveryPowerOfTwoPrefixIsANet) {
  for (const auto& c : net_patterns) {
    auto points = samples(make_sequence(GetParam(), c.seed), c.domain, c.dimension, 1u << 20);
    for (int m = 0; m <= 20; ++m)
      ASSERT_TRUE(is_02_net(std::span(points).first(size_t(1) << m)))
          << "prefix 2^" << m << ", seed " << c.seed << ", pattern (" << c.domain << ", "
          << c.dimension << ")";
  }
}

// So is every disjoint block [k 2^m, (k+1) 2^m) of the first 2^20 samples: a pattern that
// resumes at any power-of-two count is still stratified.
TEST_P(DigitalNet, EveryAlignedBlockIsANet) {
  for (const auto& c : {net_patterns[0], net_patterns[2]}) {
    auto points = samples(make_sequence(GetParam(), c.seed), c.domain, c.dimension, 1u << 20);
    for (int m = 1; m <= 20; ++m)
      for (size_t start = 0; start < points.size(); start += size_t(1) << m)
        ASSERT_TRUE(is_02_net(std::span(points).subspan(start, size_t(1) << m)))
            << "block of 2^" << m << " at " << start << ", pattern (" << c.domain << ", "
            << c.dimension << ")";
  }
}

INSTANTIATE_TEST_SUITE_P(Base2, DigitalNet, testing::Values("pmj02", "sobol-owen", "sobol-xor"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// pj: at 4^k samples one point per cell of the 2^k x 2^k grid; at 2 * 4^k two per cell.
// pmj adds one point per 1/n strip of each axis. Both hold for the whole table (2^16
// samples) in the pixel's pattern (dimension pair 0), which reads its table in order; the
// other pairs, read in a shuffled order, keep the squares.
void expect_progressive_jitter(const std::vector<Point2>& points, bool strips,
                               const std::string& what) {
  for (int m = 0; (size_t(1) << m) <= points.size(); ++m) {
    auto prefix = std::span(points).first(size_t(1) << m);
    uint32_t side = 1u << (m / 2);
    EXPECT_TRUE(each_cell_holds(prefix, side, side, m % 2 ? 2 : 1)) << what << " squares, 2^" << m;
    if (strips) {
      EXPECT_TRUE(each_cell_holds(prefix, 1u << m, 1, 1)) << what << " x strips, 2^" << m;
      EXPECT_TRUE(each_cell_holds(prefix, 1, 1u << m, 1)) << what << " y strips, 2^" << m;
    }
  }
}

TEST(ProgressiveJittered, PjPrefixesAreJitteredInSquares) {
  Sequence pj = make_sequence("pj", 4);
  for (uint32_t dimension : {0u, 31u, 32u, 77u})
    expect_progressive_jitter(samples(pj, 3, dimension, 1u << 16), false,
                              "dimension " + std::to_string(dimension));
}

TEST(ProgressiveJittered, PmjPrefixesAreStratifiedInSquaresAndStrips) {
  Sequence pmj = make_sequence("pmj", 4);
  for (uint64_t domain : {0u, 3u, 999u})
    for (uint32_t dimension : {0u, 5u, 31u, 40u})
      expect_progressive_jitter(samples(pmj, domain, dimension, 1u << 16), dimension == 0,
                                "pattern (" + std::to_string(domain) + ", " +
                                    std::to_string(dimension) + ")");
}

TEST(ProgressiveJittered, GeneratorOutputIsStratifiedBeforeScrambling) {
  for (Jitter kind : {Jitter::pj, Jitter::pmj}) {
    auto fixed = generate_progressive_jittered(kind, 1u << 12, 99);
    std::vector<Point2> points;
    for (auto [x, y] : fixed) points.push_back({to_unit_float(x), to_unit_float(y)});
    expect_progressive_jitter(points, kind == Jitter::pmj, "generator");
  }
}

// Halton (2,3): any 2^a 3^b consecutive indices fill the 2^a x 3^b grid once, so the
// random start of each pattern keeps every such prefix stratified.
TEST(Halton, OwenScrambledPrefixesFillTheMixedRadixGrids) {
  Sequence halton = make_sequence("halton-owen", 6);
  for (uint64_t domain : {0u, 8u, 4242u}) {
    auto points = samples(halton, domain, 0, 2 * 3 * 3 * 1024 * 27);
    for (uint32_t two = 1; two <= 1024; two *= 2)
      for (uint32_t three = 1; three <= 729 && size_t(two) * three <= points.size(); three *= 3)
        EXPECT_TRUE(each_cell_holds(std::span(points).first(size_t(two) * three), two, three, 1))
            << two << " x " << three << ", domain " << domain;
  }
}

// Pairs of one domain use distinct primes, so by the Chinese remainder theorem any
// 2^a 17 consecutive indices also fill the grid of pair 0's x (base 2) against pair 3's x
// (base 17) once, whatever the two patterns' random starts: the pixel and the first light
// sample of a path are stratified jointly, which pmj02's independent pairs are not.
TEST(Halton, PairsOfOneDomainAreJointlyStratified) {
  Sequence halton = make_sequence("halton-owen", 6);
  for (uint64_t domain : {0u, 8u, 4242u}) {
    auto pixel = samples(halton, domain, 0, 256 * 17), light = samples(halton, domain, 3, 256 * 17);
    std::vector<Point2> joint;
    for (size_t i = 0; i < pixel.size(); ++i) joint.push_back({pixel[i].x, light[i].x});
    for (uint32_t two = 1; two <= 256; two *= 2)
      EXPECT_TRUE(each_cell_holds(std::span(joint).first(size_t(two) * 17), two, 17, 1))
          << two << " x 17, domain " << domain;
  }
}

}  // namespace
}  // namespace pmj
