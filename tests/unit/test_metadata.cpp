// A render's metadata survives its EXR: every pmjtrace.* key is written and read back by one
// struct, and a missing or malformed one is refused by name.
#include <gtest/gtest.h>

#include <filesystem>

#include <ImfHeader.h>
#include <ImfDoubleAttribute.h>
#include <ImfStringAttribute.h>

#include "film/exr_file.h"
#include "film/metadata.h"

namespace pmj {
namespace {

RenderMetadata adaptive_render() {
  RenderMetadata m;
  m.sequence = "sobol-owen";
  m.seed = 18446744073709551615ull;  // beyond a double's integers
  m.scene = "scenes/dof.gltf";
  m.layout = {PixelSampling::centre, Pairing::naive, ScreenSpace::blue_noise};
  m.spp = 64;
  m.render_seconds = 1.25;
  m.shutter_open = 0.5, m.shutter_close = 0.75;
  m.scene_hash = "0123abcd";
  m.camera = "side";
  m.max_depth = 7, m.roulette_depth = 2;
  m.strategy = "light";
  m.classes = "even-odd";
  m.adaptive = RenderMetadata::Adaptive{0.002, "least-squares", 37.5};
  return m;
}

RenderMetadata merged_render() {
  RenderMetadata m = adaptive_render();
  m.adaptive = std::nullopt;
  m.ranges = {{0, 16}, {32, 8}};
  m.spp = 24;
  return m;
}

TEST(RenderMetadata, RoundTripsThroughAHeader) {
  for (const RenderMetadata& m : {RenderMetadata{}, adaptive_render(), merged_render()}) {
    Imf::Header header(4, 4);
    write_metadata(m, header);
    EXPECT_EQ(read_metadata(header), m);
  }
}

TEST(RenderMetadata, RoundTripsThroughARenderFile) {
  const auto path = std::filesystem::temp_directory_path() / "pmjtrace-metadata-test.exr";
  Film film(3, 2);
  film.at(1, 1).add(0, glm::dvec3(0.25, 0.5, 1.0));
  const RenderMetadata m = adaptive_render();
  write_exr(path.string(), film, m);
  EXPECT_EQ(read_exr_state(path.string()).metadata, m);
  std::filesystem::remove(path);
}

// Every key a render writes is read, and a file without one is refused by its name.
TEST(RenderMetadata, RefusesAFileWithoutAnyOfItsKeys) {
  RenderMetadata m = adaptive_render();
  Imf::Header full(4, 4);
  write_metadata(m, full);
  int keys = 0;
  for (auto dropped = full.begin(); dropped != full.end(); ++dropped) {
    const std::string name = dropped.name();
    if (name.rfind("pmjtrace.", 0) != 0) continue;
    ++keys;
    Imf::Header without(4, 4);
    for (auto it = full.begin(); it != full.end(); ++it)
      if (it.name() != name) without.insert(it.name(), it.attribute());
    if (name == "pmjtrace.adaptiveThreshold") {  // then it reads as a uniform render
      EXPECT_FALSE(read_metadata(without).adaptive);
      continue;
    }
    try {
      read_metadata(without);
      ADD_FAILURE() << "read without " << name;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(keys, 21);  // every key but pmjtrace.sampleRanges, which adaptive renders lack
}

TEST(RenderMetadata, RefusesMissingAndMalformedKeysByName) {
  Imf::Header header(4, 4);
  write_metadata(RenderMetadata{}, header);
  header.insert("pmjtrace.pairing", Imf::StringAttribute("diagonal"));
  try {
    read_metadata(header);
    FAIL() << "an unknown pairing was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pmjtrace.pairing"), std::string::npos) << e.what();
  }
  header.insert("pmjtrace.pairing", Imf::StringAttribute("naive"));
  header.insert("pmjtrace.seed", Imf::StringAttribute("-3"));
  EXPECT_THROW(read_metadata(header), std::runtime_error);
  header.insert("pmjtrace.seed", Imf::StringAttribute("3"));
  header.insert("pmjtrace.sampleRanges", Imf::StringAttribute("0:16,8"));
  EXPECT_THROW(read_metadata(header), std::runtime_error);
  header.insert("pmjtrace.sampleRanges", Imf::StringAttribute("0:16"));
  header.insert("pmjtrace.maxDepth", Imf::DoubleAttribute(2.5));
  EXPECT_THROW(read_metadata(header), std::runtime_error);
  Imf::Header empty(4, 4);
  try {
    read_metadata(empty);
    FAIL() << "a header without pmjtrace's keys was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pmjtrace.sequence"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pmj
