// Sample ranges as the EXR and --sample-range write them, and their union.
#include <gtest/gtest.h>

#include "film/sample_ranges.h"

namespace pmj {
namespace {

TEST(SampleRanges, FormatAndParseRoundTrip) {
  const SampleRanges ranges{{0, 16}, {32, 16}, {4294967294u, 1}};
  EXPECT_EQ(format_sample_ranges(ranges), "0:16,32:16,4294967294:1");
  EXPECT_EQ(parse_sample_ranges(format_sample_ranges(ranges)), ranges);
  EXPECT_EQ(samples_in(ranges), 33u);
}

TEST(SampleRanges, ParseRefusesWhatIsNotARange) {
  for (const char* text : {"", "16", "0:", ":4", "0:0", "-1:4", "0:4,", "0:4;8:4", "0:4 ", "4294967295:2",
                           "0:99999999999", "a:b", "0x0:4"})
    EXPECT_FALSE(parse_sample_ranges(text)) << "'" << text << "'";
}

TEST(SampleRanges, UnionSortsAndJoinsTouchingRanges) {
  EXPECT_EQ(disjoint_union({{8, 8}, {0, 8}, {20, 4}}), (SampleRanges{{0, 16}, {20, 4}}));
  EXPECT_EQ(disjoint_union({}), SampleRanges{});
  SampleRanges ones;
  for (uint32_t i = 16; i-- > 0;) ones.push_back({i, 1});
  EXPECT_EQ(disjoint_union(ones), (SampleRanges{{0, 16}}));
}

TEST(SampleRanges, UnionRefusesOverlapsAndSaysWhere) {
  SampleRange shared;
  EXPECT_FALSE(disjoint_union({{0, 16}, {12, 8}}, &shared));
  EXPECT_EQ(shared, (SampleRange{12, 4}));
  EXPECT_FALSE(disjoint_union({{40, 2}, {0, 64}}, &shared));  // one inside another
  EXPECT_EQ(shared, (SampleRange{40, 2}));
  EXPECT_FALSE(disjoint_union({{5, 1}, {5, 1}}, &shared));
  EXPECT_EQ(shared, (SampleRange{5, 1}));
}

}  // namespace
}  // namespace pmj
