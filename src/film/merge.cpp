#include "film/merge.h"

#include <cstdio>
#include <stdexcept>
#include <string_view>

namespace pmj {

namespace {

// The fields two renders must share, with their names in the file.
void check_same_image(const NamedRender& first, const NamedRender& other) {
  const RenderMetadata &a = first.render.metadata, &b = other.render.metadata;
  auto differ = [&](const char* field, std::string_view x, std::string_view y) {
    if (x != y)
      throw std::runtime_error(other.path + ": " + field + " is '" + std::string(y) + "', not the '" +
                               std::string(x) + "' of " + first.path);
  };
  auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", v);
    return std::string(text);
  };
  differ("pmjtrace.sceneHash (the scene's files)", a.scene_hash, b.scene_hash);
  differ("pmjtrace.sequence", a.sequence, b.sequence);
  differ("pmjtrace.seed", std::to_string(a.seed), std::to_string(b.seed));
  differ("pmjtrace.pixelSampling", pixel_sampling_name(a.layout.pixel), pixel_sampling_name(b.layout.pixel));
  differ("pmjtrace.pairing", pairing_name(a.layout.pairing), pairing_name(b.layout.pairing));
  differ("pmjtrace.screenSpace", screen_space_name(a.layout.screen), screen_space_name(b.layout.screen));
  const Film &fa = first.render.film, &fb = other.render.film;
  differ("the image size", std::to_string(fa.width) + "x" + std::to_string(fa.height),
         std::to_string(fb.width) + "x" + std::to_string(fb.height));
  differ("pmjtrace.camera", a.camera, b.camera);
  differ("pmjtrace.environment", a.environment, b.environment);
  differ("pmjtrace.shutterOpen", number(a.shutter_open), number(b.shutter_open));
  differ("pmjtrace.shutterClose", number(a.shutter_close), number(b.shutter_close));
  differ("pmjtrace.intersection", a.intersection, b.intersection);
  differ("pmjtrace.maxDepth", std::to_string(a.max_depth), std::to_string(b.max_depth));
  differ("pmjtrace.rouletteDepth", std::to_string(a.roulette_depth), std::to_string(b.roulette_depth));
  differ("pmjtrace.strategy", a.strategy, b.strategy);
  differ("pmjtrace.classes", a.classes, b.classes);
}

// A uniform render whose pixels all end where its ranges do, holding no more samples.
void check_uniform(const NamedRender& input) {
  const RenderMetadata& m = input.render.metadata;
  if (m.adaptive)
    throw std::runtime_error(input.path + ": an adaptive render (pmjtrace.adaptiveThreshold): its pixels hold "
                             "different sample counts, which no sample range describes");
  if (m.ranges.empty()) throw std::runtime_error(input.path + ": no pmjtrace.sampleRanges");
  const uint64_t end = m.ranges.back().end(), held = samples_in(m.ranges);
  const Film& film = input.render.film;
  for (size_t i = 0; i < film.pixels.size(); ++i) {
    const PixelSums& p = film.pixels[i];
    if (p.next != end || p.samples() > held)
      throw std::runtime_error(input.path + ": pixel (" + std::to_string(i % size_t(film.width)) + ", " +
                               std::to_string(i / size_t(film.width)) + ") holds " + std::to_string(p.samples()) +
                               " samples up to index " + std::to_string(p.next) + ", which its pmjtrace.sampleRanges '" +
                               format_sample_ranges(m.ranges) + "' do not");
  }
}

}  // namespace

RenderFile merge_renders(const std::vector<NamedRender>& inputs) {
  if (inputs.empty()) throw std::runtime_error("nothing to merge");
  SampleRanges all;
  for (const NamedRender& input : inputs) {
    check_uniform(input);
    check_same_image(inputs.front(), input);
    all.insert(all.end(), input.render.metadata.ranges.begin(), input.render.metadata.ranges.end());
  }
  SampleRange shared;
  const std::optional<SampleRanges> held = disjoint_union(all, &shared);
  if (!held) {
    // Name the two files that hold the shared indices.
    std::vector<std::string> holders;
    for (const NamedRender& input : inputs)
      for (const SampleRange& r : input.render.metadata.ranges)
        if (r.start < shared.end() && shared.start < r.end()) holders.push_back(input.path);
    throw std::runtime_error(holders.at(0) + " and " + holders.at(1) + " both hold samples " +
                             format_sample_ranges({shared}) + " (pmjtrace.sampleRanges): the ranges overlap");
  }
  RenderFile merged{Film(inputs.front().render.film.width, inputs.front().render.film.height),
                    inputs.front().render.metadata, {}};
  merged.metadata.render_seconds = 0;
  for (const NamedRender& input : inputs) {
    merged.metadata.render_seconds += input.render.metadata.render_seconds;
    for (size_t i = 0; i < merged.film.pixels.size(); ++i) merged.film.pixels[i].merge(input.render.film.pixels[i]);
  }
  for (PixelSums& p : merged.film.pixels) p.next = uint32_t(held->back().end());
  merged.metadata.ranges = *held;
  merged.metadata.spp = double(samples_in(*held));
  return merged;
}

}  // namespace pmj
