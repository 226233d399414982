#include "film/metadata.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include <ImfDoubleAttribute.h>
#include <ImfHeader.h>
#include <ImfStringAttribute.h>

namespace pmj {

namespace {

// Every key, once.
namespace key {
constexpr const char* sequence = "pmjtrace.sequence";
constexpr const char* seed = "pmjtrace.seed";
constexpr const char* scene = "pmjtrace.scene";
constexpr const char* scene_hash = "pmjtrace.sceneHash";
constexpr const char* camera = "pmjtrace.camera";
constexpr const char* environment = "pmjtrace.environment";
constexpr const char* pixel_sampling = "pmjtrace.pixelSampling";
constexpr const char* pairing = "pmjtrace.pairing";
constexpr const char* screen_space = "pmjtrace.screenSpace";
constexpr const char* spp = "pmjtrace.spp";
constexpr const char* render_seconds = "pmjtrace.renderTimeSeconds";
constexpr const char* shutter_open = "pmjtrace.shutterOpen";
constexpr const char* shutter_close = "pmjtrace.shutterClose";
constexpr const char* intersection = "pmjtrace.intersection";
constexpr const char* max_depth = "pmjtrace.maxDepth";
constexpr const char* roulette_depth = "pmjtrace.rouletteDepth";
constexpr const char* strategy = "pmjtrace.strategy";
constexpr const char* classes = "pmjtrace.classes";
constexpr const char* sample_ranges = "pmjtrace.sampleRanges";
constexpr const char* adaptive_threshold = "pmjtrace.adaptiveThreshold";
constexpr const char* adaptive_rule = "pmjtrace.adaptiveRule";
constexpr const char* mean_spp = "pmjtrace.meanSpp";
}  // namespace key

void put(Imf::Header& header, const char* key, const std::string& value) {
  header.insert(key, Imf::StringAttribute(value));
}
void put(Imf::Header& header, const char* key, std::string_view value) { put(header, key, std::string(value)); }
void put(Imf::Header& header, const char* key, double value) { header.insert(key, Imf::DoubleAttribute(value)); }

class Reader {
 public:
  explicit Reader(const Imf::Header& header) : header_(header) {}

  const std::string* text(const char* key) const {
    const auto* a = header_.findTypedAttribute<Imf::StringAttribute>(key);
    return a ? &a->value() : nullptr;
  }
  const std::string& required_text(const char* key) const {
    if (const std::string* t = text(key)) return *t;
    throw missing(key);
  }
  std::optional<double> number(const char* key) const {
    const auto* a = header_.findTypedAttribute<Imf::DoubleAttribute>(key);
    return a ? std::optional(a->value()) : std::nullopt;
  }
  double required_number(const char* key) const {
    if (auto n = number(key)) return *n;
    throw missing(key);
  }
  int required_integer(const char* key) const {
    const double n = required_number(key);
    if (!(n >= 0 && n <= 1e6) || n != std::floor(n))
      throw std::runtime_error("the attribute '" + std::string(key) + "' holds " + std::to_string(n) +
                               ", not a count");
    return int(n);
  }
  // A text that `parse` turns into a value.
  template <class Parse>
  auto parsed(const char* key, Parse parse) const {
    const std::string& t = required_text(key);
    if (auto value = parse(t)) return *value;
    throw malformed(key, t);
  }
  std::runtime_error malformed(const char* key, const std::string& value) const {
    return std::runtime_error("the attribute '" + std::string(key) + "' holds '" + value + "', which pmjtrace does not know");
  }

 private:
  std::runtime_error missing(const char* key) const {
    return std::runtime_error("no '" + std::string(key) + "' attribute (not written by pmjtrace render)");
  }
  const Imf::Header& header_;
};

std::optional<uint64_t> parse_seed(const std::string& text) {
  uint64_t value;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

void write_metadata(const RenderMetadata& m, Imf::Header& header) {
  put(header, key::sequence, m.sequence);
  put(header, key::seed, std::to_string(m.seed));
  put(header, key::scene, m.scene);
  put(header, key::scene_hash, m.scene_hash);
  put(header, key::camera, m.camera);
  put(header, key::environment, m.environment);
  put(header, key::pixel_sampling, pixel_sampling_name(m.layout.pixel));
  put(header, key::pairing, pairing_name(m.layout.pairing));
  put(header, key::screen_space, screen_space_name(m.layout.screen));
  put(header, key::spp, m.spp);
  put(header, key::render_seconds, m.render_seconds);
  put(header, key::shutter_open, m.shutter_open);
  put(header, key::shutter_close, m.shutter_close);
  put(header, key::intersection, m.intersection);
  put(header, key::max_depth, double(m.max_depth));
  put(header, key::roulette_depth, double(m.roulette_depth));
  put(header, key::strategy, m.strategy);
  put(header, key::classes, m.classes);
  if (!m.ranges.empty()) put(header, key::sample_ranges, format_sample_ranges(m.ranges));
  if (m.adaptive) {
    put(header, key::adaptive_threshold, m.adaptive->threshold);
    put(header, key::adaptive_rule, m.adaptive->rule);
    put(header, key::mean_spp, m.adaptive->mean_spp);
  }
}

RenderMetadata read_metadata(const Imf::Header& header) {
  const Reader r(header);
  RenderMetadata m;
  m.sequence = r.required_text(key::sequence);
  m.seed = r.parsed(key::seed, parse_seed);
  m.scene = r.required_text(key::scene);
  m.scene_hash = r.required_text(key::scene_hash);
  m.camera = r.required_text(key::camera);
  m.environment = r.required_text(key::environment);
  m.layout.pixel = r.parsed(key::pixel_sampling, parse_pixel_sampling);
  m.layout.pairing = r.parsed(key::pairing, parse_pairing);
  m.layout.screen = r.parsed(key::screen_space, parse_screen_space);
  m.spp = r.required_number(key::spp);
  m.render_seconds = r.required_number(key::render_seconds);
  m.shutter_open = r.required_number(key::shutter_open);
  m.shutter_close = r.required_number(key::shutter_close);
  m.intersection = r.required_text(key::intersection);
  m.max_depth = r.required_integer(key::max_depth);
  m.roulette_depth = r.required_integer(key::roulette_depth);
  m.strategy = r.required_text(key::strategy);
  m.classes = r.required_text(key::classes);
  if (r.text(key::sample_ranges)) m.ranges = r.parsed(key::sample_ranges, parse_sample_ranges);
  if (auto threshold = r.number(key::adaptive_threshold))
    m.adaptive = RenderMetadata::Adaptive{*threshold, r.required_text(key::adaptive_rule),
                                          r.required_number(key::mean_spp)};
  return m;
}

}  // namespace pmj
