#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "samplers/bits.h"
#include "samplers/hash.h"
#include "samplers/sequence.h"

namespace pmj {
namespace {

TEST(UnitFloat, ExtremeBitPatternsStayBelowOne) {
  for (uint32_t u : {0u, 1u, 0x7fffffffu, 0x80000000u, 0xffffff00u, 0xfffffffeu, 0xffffffffu}) {
    float x = to_unit_float(u);
    EXPECT_GE(x, 0.0f) << u;
    EXPECT_LT(x, 1.0f) << u;
    EXPECT_LT(x * 1024.0f, 1024.0f) << u;
  }
  EXPECT_EQ(to_unit_float(0xffffffffu), 1.0f - 0x1p-24f);
  // The conversion this replaces: it really does reach 1.
  EXPECT_EQ(float(0xffffffffu) * 0x1p-32f, 1.0f);
}

TEST(UnitFloat, KeepsStratumOfTopBits) {
  for (uint32_t cell = 0; cell < 1024; ++cell)
    for (uint32_t low : {0u, 0x3fffffu}) {
      float x = to_unit_float((cell << 22) | low);
      EXPECT_EQ(uint32_t(std::floor(double(x) * 1024)), cell);
    }
}

TEST(ReverseBits, IsAnInvolution) {
  SplitMix64 rng(7);
  for (int i = 0; i < 1000; ++i) {
    uint32_t x = rng.next_u32();
    EXPECT_EQ(reverse_bits(reverse_bits(x)), x);
  }
  EXPECT_EQ(reverse_bits(0x00000001u), 0x80000000u);
  EXPECT_EQ(reverse_bits(0x0000000fu), 0xf0000000u);
}

// Nested uniform scrambling of an index maps each aligned block of 2^m onto an aligned
// block of 2^m, one to one: the property that keeps shuffled patterns progressive.
TEST(NestedUniformScramble, MapsAlignedBlocksOntoAlignedBlocks) {
  for (uint32_t seed : {0u, 1u, 0xdeadbeefu, 0x12345678u}) {
    for (int m = 0; m <= 12; ++m) {
      for (uint32_t block : {0u, 1u, 5u, 1000u}) {
        std::set<uint32_t> images;
        uint32_t base = block << m;
        for (uint32_t j = 0; j < (1u << m); ++j) images.insert(nested_uniform_scramble(base + j, seed));
        ASSERT_EQ(images.size(), size_t(1) << m);
        uint32_t first = *images.begin();
        EXPECT_EQ(first & ((1u << m) - 1), 0u) << "block not aligned, m=" << m;
        EXPECT_EQ(*images.rbegin(), first + (1u << m) - 1) << "not one block, m=" << m;
      }
    }
  }
}

TEST(NestedUniformScramble, DependsOnTheSeed) {
  int differ = 0;
  for (uint32_t i = 0; i < 1000; ++i)
    differ += nested_uniform_scramble(i, 1) != nested_uniform_scramble(i, 2);
  EXPECT_GT(differ, 990);
}

TEST(IndexClass, EveryAlignedBlockOfFourSplitsEvenly) {
  for (uint32_t start = 0; start < 4096; start += 4) {
    int a = 0;
    for (uint32_t i = start; i < start + 4; ++i) a += index_class(i) == 0;
    EXPECT_EQ(a, 2) << start;
  }
  // Both samples of a 2-sample prefix share a class: adaptive decisions need 4 samples.
  EXPECT_EQ(index_class(0), index_class(1));
  EXPECT_EQ(index_class(2), index_class(3));
  EXPECT_NE(index_class(0), index_class(2));
}

}  // namespace
}  // namespace pmj
