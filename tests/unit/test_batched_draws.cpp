// Batched draws: every pattern's sample(indices, out) is, bit for bit, its sample(i) at each
// index, on every instruction set the kernels were compiled for that this CPU runs; and a
// PixelSampler's batched get is start(i) then get at each index, in every pairing and
// screen-space mode the sequence supports.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "samplers/batched_draws.h"
#include "samplers/hash.h"
#include "sampling/pixel_sampler.h"
#include "support/sequence_sampling.h"

namespace pmj {
namespace {

bool same_bits(Point2 a, Point2 b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The ends of every power-of-two range, then random indices: below 2^16 (inside pj's and
// pmj's first table, which they draw vectorised) and anywhere, mixed.
std::vector<uint32_t> index_pool(uint64_t seed) {
  std::vector<uint32_t> pool = {0, 0xffffffffu};
  for (int k = 1; k < 32; ++k) pool.push_back((1u << k) - 1), pool.push_back(1u << k);
  SplitMix64 rng(seed);
  for (int i = 0; i < 1000; ++i) pool.push_back(i % 2 ? rng.below(1u << 16) : rng.next_u32());
  return pool;
}

// Every pool entry in batches of each length (the last one shorter), the pattern's batched
// draw against its draws one at a time. A sentinel past each batch must stay as it was.
template <class Pattern>
void expect_batches_match(const Pattern& pattern, const std::vector<uint32_t>& pool, const std::string& what) {
  constexpr Point2 sentinel{-1.0f, -2.0f};
  for (size_t length : {size_t(0), size_t(1), size_t(7), size_t(17), size_t(1000)}) {
    for (size_t first = 0; first < pool.size(); first += std::max(length, size_t(1))) {
      const size_t n = std::min(length, pool.size() - first);
      const std::span<const uint32_t> indices(pool.data() + first, n);
      std::vector<Point2> out(n + 1, sentinel);
      pattern.sample(indices, std::span(out).first(n));
      for (size_t k = 0; k < n; ++k)
        ASSERT_TRUE(same_bits(out[k], pattern.sample(indices[k])))
            << what << ", length " << length << ": index " << indices[k] << " gave " << out[k].x << ", "
            << out[k].y;
      ASSERT_TRUE(same_bits(out[n], sentinel)) << what << ", length " << length << ": wrote past the batch";
    }
  }
}

class BatchedDraws : public testing::TestWithParam<std::string> {
 protected:
  void TearDown() override { batched::use_target(0); }
};

// Shuffled patterns of the pixel's pair (pj and pmj read it in order) and of others, and
// ordered ones where the sequence has them, in two domains.
TEST_P(BatchedDraws, MatchScalarDrawsOnEveryInstructionSet) {
  const Sequence sequence = make_sequence(GetParam(), 7);
  const std::vector<uint32_t> pool = index_pool(3);
  const std::vector<int64_t> targets = batched::targets();
  for (int64_t target : targets) {
    batched::use_target(target);
    const std::string name(batched::target_name(target));
    ASSERT_EQ(batched::current_target(), target) << name << " was not the one the kernels ran on";
    std::visit(
        [&](const auto& s) {
          for (uint64_t domain : {uint64_t(0), uint64_t(0x123456789abcdefull)})
            for (uint32_t dimension : {0u, 1u, 5u, 40u}) {
              const std::string where =
                  name + ", pattern (" + std::to_string(domain) + ", " + std::to_string(dimension);
              expect_batches_match(s.pattern(domain, dimension), pool, where + ")");
              if constexpr (OrderedSequence<std::decay_t<decltype(s)>>)
                expect_batches_match(s.ordered_pattern(domain, dimension), pool, where + ", ordered)");
            }
        },
        sequence);
    if (HasFatalFailure()) return;
  }
}

// The same values as start(i) and get one index at a time, for every dimension at bounces
// that are cached and one that is not (pairs past 64), batches longer than the chunk the
// index maps are read in included.
TEST_P(BatchedDraws, PixelSamplerBatchesMatchOneIndexAtATime) {
  const Sequence sequence = make_sequence(GetParam(), 11);
  std::vector<uint32_t> pool = index_pool(5);
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        for (Pairing pairing : all_pairings)
          for (ScreenSpace screen : all_screen_spaces) {
            if (!supports_pairing<S>(pairing) || !supports_screen_space<S>(screen)) continue;
            for (PixelSampling pixel : {PixelSampling::box, PixelSampling::centre})
              for (bool lens_drawn : {false, true}) {
                PixelSampler<S> samples(s, {pixel, pairing, screen}, lens_drawn);
                for (auto [x, y] : {std::pair{0, 0}, std::pair{37, 5}}) {
                  samples.start_pixel(x, y);
                  for (Dimension dimension : {Dimension::pixel, Dimension::lens, Dimension::time, Dimension::light,
                                              Dimension::bsdf, Dimension::choices})
                    for (uint32_t bounce : {0u, 1u, 21u})
                      for (size_t length : {size_t(7), size_t(300)}) {
                        std::rotate(pool.begin(), pool.begin() + 61, pool.end());
                        const std::span<const uint32_t> indices(pool.data(), length);
                        std::vector<Point2> out(length);
                        samples.get(dimension, bounce, indices, out);
                        for (size_t k = 0; k < length; ++k) {
                          samples.start(indices[k]);
                          ASSERT_TRUE(same_bits(out[k], samples.get(dimension, bounce)))
                              << pairing_name(pairing) << ", " << screen_space_name(screen) << ", "
                              << pixel_sampling_name(pixel) << (lens_drawn ? ", lens" : "") << ", pixel " << x << ","
                              << y << ", pair " << pair_index(dimension, bounce) << ", index " << indices[k];
                        }
                      }
                }
              }
          }
      },
      sequence);
}

INSTANTIATE_TEST_SUITE_P(Registry, BatchedDraws, testing::ValuesIn(test::all_sequence_names()),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// The build sets no -march, so the kernels exist for the portable fallback (one lane of
// plain C++, or Highway's emulated 128-bit vectors with GCC from 12.3), which every x86-64
// CPU runs, and for at least one vector instruction set this CPU has: the comparisons above
// cover both. Unpinned, the kernels run on the best.
TEST(BatchedDrawTargets, IncludeTheFallbackAndAVectorInstructionSet) {
  const std::vector<int64_t> targets = batched::targets();
  std::string names;
  for (int64_t target : targets) names += std::string(batched::target_name(target)) + " ";
  RecordProperty("targets", names);
  std::printf("batched draws compared on: %s\n", names.c_str());
  ASSERT_GE(targets.size(), 2u) << names;
  const std::string_view fallback = batched::target_name(targets.back());
  EXPECT_TRUE(fallback == "SCALAR" || fallback == "EMU128") << names;
  EXPECT_EQ(batched::current_target(), targets.front());
}

}  // namespace
}  // namespace pmj
