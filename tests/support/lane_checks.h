// What the vector kernels' tests share: random floats and points from a fixed-seed generator,
// and a bit-for-bit comparison of 3-vectors.
#pragma once

#include <string>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "samplers/bits.h"
#include "samplers/hash.h"

namespace pmj::test {

inline float uniform(SplitMix64& rng) { return to_unit_float(rng.next_u32()); }

// Uniform in the cube of side `side` about the origin.
inline glm::vec3 in_cube(SplitMix64& rng, float side) {
  return side * glm::vec3(uniform(rng) - 0.5f, uniform(rng) - 0.5f, uniform(rng) - 0.5f);
}

// Every component of a equals b's, bit for bit (EXPECT_EQ on floats: exact).
inline void expect_bits(glm::vec3 a, glm::vec3 b, const std::string& what) {
  EXPECT_EQ(a.x, b.x) << what;
  EXPECT_EQ(a.y, b.y) << what;
  EXPECT_EQ(a.z, b.z) << what;
}

}  // namespace pmj::test
