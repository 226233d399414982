// A render's metadata survives its EXR: every pmjtrace.* key is written and read back by one
// struct, files from before a key existed read its old meaning, and a malformed one is
// refused by name.
#include <gtest/gtest.h>

#include <filesystem>

#include <ImfHeader.h>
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
  m.adaptive = RenderMetadata::Adaptive{0.002, "least-squares", 37.5};
  return m;
}

TEST(RenderMetadata, RoundTripsThroughAHeader) {
  for (const RenderMetadata& m : {RenderMetadata{}, adaptive_render()}) {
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

// Files written before pairings and screen-space modes were offered hold shuffled,
// independent samples; before the least-squares rule, adaptive renders used the relative one.
TEST(RenderMetadata, AbsentKeysReadTheirOldMeaning) {
  RenderMetadata m = adaptive_render();
  Imf::Header full(4, 4);
  write_metadata(m, full);
  Imf::Header old(4, 4);
  for (auto it = full.begin(); it != full.end(); ++it) {
    const std::string name = it.name();
    if (name == "pmjtrace.pairing" || name == "pmjtrace.screenSpace" || name == "pmjtrace.adaptiveRule") continue;
    old.insert(name, it.attribute());
  }
  const RenderMetadata read = read_metadata(old);
  EXPECT_EQ(read.layout.pairing, Pairing::shuffled);
  EXPECT_EQ(read.layout.screen, ScreenSpace::independent);
  ASSERT_TRUE(read.adaptive);
  EXPECT_EQ(read.adaptive->rule, "relative");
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
