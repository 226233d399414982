// Registry, range, determinism and random access, for every registered sequence.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>

#include "samplers/hash.h"
#include "support/sequence_sampling.h"

namespace pmj {
namespace {

using test::samples;

bool same_bits(Point2 a, Point2 b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class EverySequence : public testing::TestWithParam<std::string> {};

TEST_P(EverySequence, NameRoundTrips) {
  EXPECT_EQ(sequence_name(make_sequence(GetParam(), 1)), GetParam());
}

// Indices, domains and dimensions at the ends of their ranges, and random ones.
TEST_P(EverySequence, ValuesAreInUnitSquareEverywhere) {
  Sequence seq = make_sequence(GetParam(), 3);
  SplitMix64 rng(11);
  std::vector<uint32_t> indices = {0, 1, 2, 3, 65535, 65536, 0x7fffffff, 0x80000000, 0xfffffffe,
                                   0xffffffff};
  for (int i = 0; i < 200; ++i) indices.push_back(rng.next_u32());
  for (uint64_t domain : {uint64_t(0), uint64_t(1), ~uint64_t(0), rng.next()})
    for (uint32_t dimension : {0u, 1u, 31u, 32u, 1000u, 0xffffffffu})
      for (uint32_t i : indices) {
        Point2 p = samples(seq, domain, dimension, 1, i)[0];
        ASSERT_TRUE(p.x >= 0.0f && p.x < 1.0f && p.y >= 0.0f && p.y < 1.0f)
            << "sample " << i << " of (" << domain << ", " << dimension << ") = " << p.x << ", "
            << p.y;
      }
}

// Random access: any order gives the same bits as a sequential pass; a second sequence
// with the same seed replays them.
TEST_P(EverySequence, RandomAccessEqualsSequentialAndReplays) {
  Sequence seq = make_sequence(GetParam(), 5);
  Sequence again = make_sequence(GetParam(), 5);
  constexpr uint32_t n = 4096;
  for (uint32_t dimension : {0u, 7u, 40u}) {
    auto sequential = samples(seq, 9, dimension, n);
    for (uint32_t k = 0; k < n; ++k) {
      uint32_t i = n - 1 - k;
      ASSERT_TRUE(same_bits(samples(again, 9, dimension, 1, i)[0], sequential[i])) << i;
    }
    // A run starting part-way through the sequence agrees too.
    auto tail = samples(seq, 9, dimension, n / 2, n / 2);
    for (uint32_t i = 0; i < n / 2; ++i) ASSERT_TRUE(same_bits(tail[i], sequential[n / 2 + i]));
  }
}

double share_differing(const std::vector<Point2>& a, const std::vector<Point2>& b) {
  size_t differ = 0;
  for (size_t i = 0; i < a.size(); ++i) differ += a[i].x != b[i].x && a[i].y != b[i].y;
  return double(differ) / a.size();
}

TEST_P(EverySequence, SeedsAndPatternsDiffer) {
  auto base = samples(make_sequence(GetParam(), 1), 0, 0, 1024);
  EXPECT_GT(share_differing(base, samples(make_sequence(GetParam(), 2), 0, 0, 1024)), 0.99);
  Sequence seq = make_sequence(GetParam(), 1);
  EXPECT_GT(share_differing(base, samples(seq, 1, 0, 1024)), 0.99);
  EXPECT_GT(share_differing(base, samples(seq, 0, 1, 1024)), 0.99);
}

INSTANTIATE_TEST_SUITE_P(Registry, EverySequence, testing::ValuesIn(test::all_sequence_names()),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(Registry, UnknownNameListsTheKnownOnes) {
  try {
    make_sequence("sobol-owenn", 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sobol-owenn"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("pmj02"), std::string::npos);
  }
}

TEST(Registry, HoldsEverySequenceTheModuleOffers) {
  std::vector<std::string> expected = {"random",     "halton-rot", "halton-owen",
                                       "sobol-rot",  "sobol-xor",  "sobol-owen",
                                       "pj",         "pmj",        "pmj02",
                                       "pjbn",       "pmjbn",      "pmj02bn"};
  EXPECT_EQ(test::all_sequence_names(), expected);
}

// Helmer et al.'s construction: sample 2^k + i lies in the sibling stratum, at resolution
// 2^-(k+1), of sample i ^ xor_k. The xor values are those published for pmj02; checking
// them against the Stirling matrices ties the matrices to the construction.
TEST(Pmj02, MatricesReproduceThePublishedXorValues) {
  constexpr uint32_t xor_x[] = {0, 0, 2, 6, 6, 0xe, 0x36, 0x4e, 0x16, 0x2e};
  constexpr uint32_t xor_y[] = {0, 1, 3, 3, 7, 0x1b, 0x27, 0xb, 0x17, 0x13b};
  for (uint32_t k = 0; k < 10; ++k) {
    uint32_t top = ~0u << (31 - k);  // the first k + 1 digits
    for (uint32_t i = 0; i < (1u << k); ++i) {
      auto p = Pmj02Sequence::digital_point((1u << k) + i);
      auto qx = Pmj02Sequence::digital_point(i ^ xor_x[k]);
      auto qy = Pmj02Sequence::digital_point(i ^ xor_y[k]);
      ASSERT_EQ(p[0] & top, (qx[0] & top) ^ (0x80000000u >> k)) << "x, k=" << k << " i=" << i;
      ASSERT_EQ(p[1] & top, (qy[1] & top) ^ (0x80000000u >> k)) << "y, k=" << k << " i=" << i;
    }
  }
}

}  // namespace
}  // namespace pmj
