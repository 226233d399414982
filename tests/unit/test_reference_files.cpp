// The shipped reference images hold what the reference format promises: R, G, B in half
// floats, and every variance in 32-bit floats (a half float flushes the variances of dim,
// smooth pixels to zero, and `check` would then demand those pixels exactly).
#include <gtest/gtest.h>

#include <filesystem>

#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

namespace pmj {
namespace {

TEST(ReferenceFiles, StoreVariancesIn32BitFloats) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(PMJTRACE_REFERENCES_DIR)) {
    if (entry.path().extension() != ".exr") continue;
    Imf::InputFile file(entry.path().c_str());
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
      const std::string name = it.name();
      const bool variance = name.rfind("variance.", 0) == 0 || name.rfind("sample_variance.", 0) == 0;
      if (variance) {
        EXPECT_EQ(it.channel().type, Imf::FLOAT) << entry.path().filename() << " " << name;
      } else if (name == "R" || name == "G" || name == "B") {
        EXPECT_EQ(it.channel().type, Imf::HALF) << entry.path().filename() << " " << name;
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 9);
}

}  // namespace
}  // namespace pmj
