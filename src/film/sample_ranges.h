// Which sample indices a uniform render holds: every pixel the same ranges [start, start +
// count). One render holds one range; a merge of renders holds their union, which may have
// gaps. Written as "START:COUNT" terms joined by commas ("0:64", "0:16,32:16").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pmj {

struct SampleRange {
  uint32_t start = 0, count = 0;
  uint64_t end() const { return uint64_t(start) + count; }
  bool operator==(const SampleRange&) const = default;
};

using SampleRanges = std::vector<SampleRange>;

std::string format_sample_ranges(const SampleRanges& ranges);

// nullopt for text that is not comma-joined START:COUNT terms with COUNT >= 1 and an end
// within 2^32.
std::optional<SampleRanges> parse_sample_ranges(const std::string& text);

// The sum of the counts.
uint64_t samples_in(const SampleRanges& ranges);

// The union of disjoint ranges, sorted, with touching ranges joined; nullopt when two
// overlap, with `overlap` set to the indices they share (the first such pair, in order).
std::optional<SampleRanges> disjoint_union(SampleRanges ranges, SampleRange* overlap = nullptr);

}  // namespace pmj
