#include "film/sample_ranges.h"

#include <algorithm>
#include <charconv>

namespace pmj {

std::string format_sample_ranges(const SampleRanges& ranges) {
  std::string text;
  for (const SampleRange& r : ranges) {
    if (!text.empty()) text += ',';
    text += std::to_string(r.start) + ':' + std::to_string(r.count);
  }
  return text;
}

std::optional<SampleRanges> parse_sample_ranges(const std::string& text) {
  SampleRanges ranges;
  const char* at = text.data();
  const char* end = text.data() + text.size();
  while (true) {
    SampleRange r;
    auto [colon, e1] = std::from_chars(at, end, r.start);
    if (e1 != std::errc() || colon == end || *colon != ':') return std::nullopt;
    auto [next, e2] = std::from_chars(colon + 1, end, r.count);
    if (e2 != std::errc() || r.count == 0 || r.end() > uint64_t(UINT32_MAX)) return std::nullopt;
    ranges.push_back(r);
    if (next == end) return ranges;
    if (*next != ',') return std::nullopt;
    at = next + 1;
  }
}

uint64_t samples_in(const SampleRanges& ranges) {
  uint64_t n = 0;
  for (const SampleRange& r : ranges) n += r.count;
  return n;
}

std::optional<SampleRanges> disjoint_union(SampleRanges ranges, SampleRange* overlap) {
  std::sort(ranges.begin(), ranges.end(), [](const SampleRange& a, const SampleRange& b) { return a.start < b.start; });
  SampleRanges joined;
  for (const SampleRange& r : ranges) {
    if (!joined.empty() && r.start < joined.back().end()) {
      if (overlap) {
        const uint64_t shared_end = std::min(joined.back().end(), r.end());
        *overlap = {r.start, uint32_t(shared_end - r.start)};
      }
      return std::nullopt;
    }
    if (!joined.empty() && r.start == joined.back().end())
      joined.back().count += r.count;
    else
      joined.push_back(r);
  }
  return joined;
}

}  // namespace pmj
