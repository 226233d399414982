// What a render was made with, as the pmjtrace.* attributes of its EXR: written and read
// in one place, so that every key has one spelling and one type.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <ImfForward.h>

#include "film/sample_ranges.h"
#include "sampling/sample_layout.h"

namespace pmj {

struct RenderMetadata {
  std::string sequence;        // pmjtrace.sequence
  uint64_t seed = 1;           // pmjtrace.seed, as text: a double cannot hold every seed
  std::string scene;           // pmjtrace.scene: the file as given
  std::string scene_hash;      // pmjtrace.sceneHash: of the scene's files' bytes (render/gltf_file.h)
  std::string camera;          // pmjtrace.camera: --camera as given (empty: the scene's first)
  std::string environment = "none";  // pmjtrace.environment: render/scene_lighting.h's description
  SampleLayout layout;         // pmjtrace.pixelSampling, .pairing, .screenSpace
  double spp = 0;              // pmjtrace.spp: the most samples any pixel holds
  double render_seconds = 0;   // pmjtrace.renderTimeSeconds, over every resumed run
  double shutter_open = 0, shutter_close = 0;  // pmjtrace.shutterOpen, .shutterClose
  std::string intersection = "watertight";    // pmjtrace.intersection: render/ray_tracer.h's names
  int max_depth = 0;           // pmjtrace.maxDepth
  int roulette_depth = 0;      // pmjtrace.rouletteDepth
  std::string strategy;        // pmjtrace.strategy: mis, light or bsdf
  std::string classes;         // pmjtrace.classes: sequence or even-odd (render/renderer.h)
  SampleRanges ranges;         // pmjtrace.sampleRanges: uniform renders only (empty: adaptive)

  struct Adaptive {
    double threshold = 0;  // pmjtrace.adaptiveThreshold
    std::string rule;      // pmjtrace.adaptiveRule: relative or least-squares
    double mean_spp = 0;   // pmjtrace.meanSpp
    bool operator==(const Adaptive&) const = default;
  };
  std::optional<Adaptive> adaptive;  // adaptive renders only

  bool operator==(const RenderMetadata&) const = default;
};

void write_metadata(const RenderMetadata& metadata, Imf::Header& header);

// Throws std::runtime_error naming the attribute that is missing or malformed. Every key is
// required but pmjtrace.sampleRanges (uniform renders only) and the adaptive ones (adaptive
// renders only): files from before exact merging, which lack some, cannot be resumed or
// merged at all (film/exr_file.h).
RenderMetadata read_metadata(const Imf::Header& header);

}  // namespace pmj
