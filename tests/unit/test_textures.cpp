// Textures: bilinear lookup with glTF's wrap modes, sRGB decoding, loading through the
// scene's image decoder, and their use by materials and lights.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>

#include "render/gltf_scene.h"
#include "render/lights.h"
#include "render/shading_normal.h"
#include "support/gltf_builder.h"

namespace pmj {
namespace {

Texture two_by_two(Wrap wrap) {
  Texture t;
  t.width = t.height = 2;
  t.texels = {glm::vec3(0), glm::vec3(1), glm::vec3(2), glm::vec3(3)};  // row 0: 0 1; row 1: 2 3
  t.wrap_s = t.wrap_t = wrap;
  return t;
}

TEST(Texture, BilinearBetweenTexelCentres) {
  Texture t = two_by_two(Wrap::clamp);
  EXPECT_FLOAT_EQ(t.lookup({0.25f, 0.25f}).x, 0.0f);
  EXPECT_FLOAT_EQ(t.lookup({0.75f, 0.25f}).x, 1.0f);
  EXPECT_FLOAT_EQ(t.lookup({0.25f, 0.75f}).x, 2.0f);
  EXPECT_FLOAT_EQ(t.lookup({0.5f, 0.5f}).x, 1.5f);
  EXPECT_FLOAT_EQ(t.lookup({0.5f, 0.25f}).x, 0.5f);
}

TEST(Texture, WrapModes) {
  Texture repeat = two_by_two(Wrap::repeat), clamp = two_by_two(Wrap::clamp), mirror = two_by_two(Wrap::mirror);
  EXPECT_FLOAT_EQ(repeat.lookup({1.25f, 0.25f}).x, repeat.lookup({0.25f, 0.25f}).x);
  EXPECT_FLOAT_EQ(repeat.lookup({-0.75f, 0.25f}).x, repeat.lookup({0.25f, 0.25f}).x);
  // Past the edge, repeat blends with the far side; clamp does not.
  EXPECT_FLOAT_EQ(repeat.lookup({1.0f, 0.25f}).x, 0.5f);
  EXPECT_FLOAT_EQ(clamp.lookup({1.0f, 0.25f}).x, 1.0f);
  EXPECT_FLOAT_EQ(clamp.lookup({-5.0f, 0.25f}).x, 0.0f);
  EXPECT_FLOAT_EQ(mirror.lookup({1.25f, 0.25f}).x, 1.0f);  // mirrors back onto 0.75
  EXPECT_FLOAT_EQ(mirror.lookup({1.75f, 0.25f}).x, 0.0f);
  // Non-finite or huge coordinates do not crash or overflow.
  EXPECT_TRUE(std::isfinite(repeat.lookup({1e30f, std::nanf("")}).x));
}

TEST(Texture, SrgbDecoding) {
  EXPECT_FLOAT_EQ(srgb_to_linear(0.0f), 0.0f);
  EXPECT_NEAR(srgb_to_linear(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-5f);
  EXPECT_NEAR(srgb_to_linear(0.04f), 0.04f / 12.92f, 1e-7f);
}

// A stand-in decoder for the tests (the program uses OpenImageIO): "TESTIMG w h c" and
// then the values as text.
std::string decode_test_image(const std::vector<unsigned char>& bytes, const std::string&, DecodedImage& image) {
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  std::string magic;
  if (!(in >> magic >> image.width >> image.height >> image.channels) || magic != "TESTIMG") return "not a test image";
  image.values.resize(size_t(image.width) * image.height * image.channels);
  for (float& v : image.values)
    if (!(in >> v)) return "truncated";
  return {};
}

// An emissive, textured unit quad at z = 0 facing +z, uv = (x, 1 - y) over [0,1]^2.
class TexturedScene : public testing::Test {
 protected:
  test::TemporaryDirectory dir{"textures"};
  std::vector<std::string> warnings;

  std::string scene(const std::string& image_uri, int wrap = 33071) {
    test::TestMesh quad{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {0, 1, 2, 0, 2, 3}, 0, {{0, 1}, {1, 1}, {1, 0}, {0, 0}}};
    test::TestMaterial material{glm::vec3(0.5f), glm::vec3(2.0f), image_uri, image_uri, wrap};
    test::TestCamera camera;
    return dir.file("scene.gltf", test::gltf_json({quad}, {material}, &camera));
  }
  Scene load(const std::string& path) {
    SceneLoadOptions options;
    options.decode_image = decode_test_image;
    return load_gltf_scene(path, options, warnings);
  }
};

TEST_F(TexturedScene, TexelsAreDecodedFromSrgbAndWrapModesKept) {
  dir.file("tex.img", "TESTIMG 2 1 3  0.5 0.5 0.5  1 0 0");
  Scene s = load(scene("tex.img", 33648));
  // The builder gives the base colour and the emission a glTF texture each.
  ASSERT_EQ(s.textures.size(), 2u) << (warnings.empty() ? "" : warnings[0]);
  EXPECT_NEAR(s.textures[0].texels[0].x, srgb_to_linear(0.5f), 1e-7f);
  EXPECT_FLOAT_EQ(s.textures[0].texels[1].x, 1.0f);
  EXPECT_FLOAT_EQ(s.textures[0].texels[1].y, 0.0f);
  EXPECT_EQ(s.textures[0].wrap_s, Wrap::mirror);
  const Material& m = s.materials[s.meshes[0].material];
  EXPECT_EQ(m.albedo_texture.texture, 0);
  EXPECT_EQ(m.emission_texture.texture, 1);
}

// Grey with alpha is grey: a black, opaque texel stays black (alpha once read into G and B
// made it cyan).
TEST_F(TexturedScene, GreyAndAlphaTexelsAreGrey) {
  dir.file("tex.img", "TESTIMG 2 1 2  0 1  0.5 1");
  Scene s = load(scene("tex.img"));
  ASSERT_EQ(s.textures.size(), 2u) << (warnings.empty() ? "" : warnings[0]);
  EXPECT_EQ(s.textures[0].texels[0], glm::vec3(0.0f));
  EXPECT_EQ(s.textures[0].texels[1], glm::vec3(srgb_to_linear(0.5f)));
}

TEST_F(TexturedScene, MaterialColourFollowsTheUvs) {
  dir.file("tex.img", "TESTIMG 2 1 1  0 1");
  Scene s = load(scene("tex.img"));
  const Mesh& mesh = s.meshes[0];
  const Material& m = s.materials[mesh.material];
  glm::uvec3 tri = mesh.triangles[0];  // vertices 0, 1, 2: uv (0,1), (1,1), (1,0)
  // Barycentrics (u, v) give uv = (u + v, 1 - v): u = 0.25, v = 0 is texel 0's centre.
  EXPECT_FLOAT_EQ(surface_colour(s, mesh, tri, 0.25f, 0.0f, m.albedo, m.albedo_texture).x, 0.0f);
  EXPECT_FLOAT_EQ(surface_colour(s, mesh, tri, 0.75f, 0.0f, m.albedo, m.albedo_texture).x, 0.5f);
  EXPECT_FLOAT_EQ(surface_colour(s, mesh, tri, 0.75f, 0.0f, m.emission, m.emission_texture).x, 2.0f);
}

// A light sample's radiance is the emission texture at the sampled point.
TEST_F(TexturedScene, LightSamplesReadTheEmissionTexture) {
  dir.file("tex.img", "TESTIMG 2 1 1  0.25 1");
  Scene s = load(scene("tex.img"));
  Lights lights(s);
  const Texture& t = s.textures[0];
  for (float a : {0.1f, 0.3f, 0.6f, 0.9f})
    for (float b : {0.2f, 0.7f}) {
      LightSample l = lights.sample(a, {a, b}, {0.5f, 0.5f, 1.0f});
      glm::vec2 uv(l.position.x, 1.0f - l.position.y);
      EXPECT_NEAR(l.radiance.x, 2.0f * t.lookup(uv).x, 1e-5f) << a << ", " << b;
    }
}

// KHR_texture_transform, as the extension's example gives it: offset (0, 1), a quarter turn
// and half the scale read the lower left quadrant turned clockwise; texCoord overrides.
TEST_F(TexturedScene, TextureTransform) {
  dir.file("tex.img", "TESTIMG 1 1 3  1 1 1");
  std::string json;
  {
    std::ifstream in(scene("tex.img"));
    json.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string transform =
      R"({"index":0,"extensions":{"KHR_texture_transform":{"offset":[0,1],"rotation":1.57079632679,"scale":[0.5,0.5]}}})";
  const size_t at = json.find(R"("baseColorTexture":{"index":0})");
  ASSERT_NE(at, std::string::npos);
  json.replace(at, std::string(R"("baseColorTexture":{"index":0})").size(), R"("baseColorTexture":)" + transform);
  Scene s = load(dir.file("transformed.gltf", json));
  const TextureSlot& slot = s.materials[s.meshes[0].material].albedo_texture;
  ASSERT_TRUE(slot.transformed);
  EXPECT_FALSE(s.materials[s.meshes[0].material].emission_texture.transformed);
  auto at_uv = [&](glm::vec2 uv) { return glm::vec2(slot.transform * glm::vec3(uv, 1.0f)); };
  for (auto [from, to] : {std::pair{glm::vec2(0, 0), glm::vec2(0, 1)}, {glm::vec2(1, 0), glm::vec2(0, 0.5f)},
                          {glm::vec2(0, 1), glm::vec2(0.5f, 1)}, {glm::vec2(1, 1), glm::vec2(0.5f, 0.5f)}}) {
    EXPECT_NEAR(at_uv(from).x, to.x, 1e-6f) << from.x << ", " << from.y;
    EXPECT_NEAR(at_uv(from).y, to.y, 1e-6f) << from.x << ", " << from.y;
  }
  EXPECT_TRUE(std::none_of(warnings.begin(), warnings.end(),
                           [](const std::string& w) { return w.find("KHR_texture_transform") != std::string::npos; }));

  for (const auto& [bad, message] :
       {std::pair{std::string(R"({"offset":[0]})"), "offset must be two numbers"},
        {std::string(R"({"rotation":"x"})"), "rotation must be a finite number"},
        {std::string(R"({"scale":[1,1e39]})"), "scale must be finite"},
        {std::string(R"({"texCoord":9})"), "texCoord 9 out of range"}}) {
    std::string broken = json;
    const std::string good = R"({"offset":[0,1],"rotation":1.57079632679,"scale":[0.5,0.5]})";
    broken.replace(broken.find(good), good.size(), bad);
    try {
      load(dir.file("bad.gltf", broken));
      ADD_FAILURE() << "loaded with " << bad;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

// A normal map bends the shading normal in the frame of the texture coordinates: the quad's
// u runs along +x and its v along -y, so a texel tilted toward +u leans the normal toward +x,
// one tilted toward +v toward -y; normalTexture's scale multiplies the tilt; the back face
// shows the same relief, turned.
TEST_F(TexturedScene, NormalMapBendsTheShadingNormal) {
  const float a = 0.5f;
  struct Case {
    glm::vec3 texel;
    float scale;
    glm::vec3 expected;
  };
  for (const Case& c : {Case{{0.5f, 0.5f, 1.0f}, 1.0f, {0, 0, 1}},
                        Case{{0.5f + 0.5f * std::sin(a), 0.5f, 0.5f + 0.5f * std::cos(a)}, 1.0f, {std::sin(a), 0, std::cos(a)}},
                        Case{{0.5f, 0.5f + 0.5f * std::sin(a), 0.5f + 0.5f * std::cos(a)}, 1.0f, {0, -std::sin(a), std::cos(a)}},
                        Case{{0.5f + 0.5f * std::sin(a), 0.5f, 0.5f + 0.5f * std::cos(a)}, 2.0f,
                             glm::normalize(glm::vec3(2 * std::sin(a), 0, std::cos(a)))}}) {
    dir.file("normal.img", "TESTIMG 1 1 3  " + std::to_string(c.texel.x) + " " + std::to_string(c.texel.y) + " " +
                               std::to_string(c.texel.z));
    dir.file("tex.img", "TESTIMG 1 1 3  1 1 1");
    std::string json;
    {
      std::ifstream in(scene("tex.img"));
      json.assign(std::istreambuf_iterator<char>(in), {});
    }
    // The builder's two textures (images 0 and 1) and a third, the normal map.
    auto replace = [&](const std::string& from, const std::string& to) {
      const size_t at = json.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      json.replace(at, from.size(), to);
    };
    replace(R"(],"textures":[)", R"(,{"uri":"normal.img"}],"textures":[)");
    replace(R"(],"samplers":[)", R"(,{"source":2,"sampler":0}],"samplers":[)");
    replace(R"({"name":"material0",)",
            R"({"name":"material0","normalTexture":{"index":2,"scale":)" + std::to_string(c.scale) + "},");
    Scene s = load(dir.file("normal.gltf", json));
    ASSERT_TRUE(warnings.empty()) << warnings[0];
    const Mesh& mesh = s.meshes[0];
    const Material& m = s.materials[mesh.material];
    ASSERT_GE(m.normal_texture.texture, 0);
    ASSERT_EQ(mesh.tangents.size(), mesh.positions.size());
    const glm::vec3 ng(0, 0, 1);
    for (glm::vec2 uv : {glm::vec2(0.2f, 0.3f), glm::vec2(0.6f, 0.1f)}) {
      const glm::vec3 front = shading_normal(s, mesh, m, mesh.triangles[0], uv.x, uv.y, 0.0f, ng, ng);
      const glm::vec3 back = shading_normal(s, mesh, m, mesh.triangles[0], uv.x, uv.y, 0.0f, ng, -ng);
      EXPECT_NEAR(glm::distance(front, c.expected), 0.0f, 1e-5f) << c.texel.x << " " << c.texel.y << " " << c.scale;
      EXPECT_NEAR(glm::distance(back, -c.expected), 0.0f, 1e-5f);
    }
  }
}

TEST_F(TexturedScene, MissingImageWarnsAndUsesTheFactor) {
  Scene s = load(scene("nowhere.img"));
  EXPECT_EQ(s.materials[0].albedo_texture.texture, -1);
  bool named = false;
  for (const auto& w : warnings) named = named || (w.find("image 0 'nowhere.img' cannot be read") != std::string::npos &&
                                                   w.find("material 0") != std::string::npos);
  EXPECT_TRUE(named) << (warnings.empty() ? "no warning" : warnings[0]);
}

TEST_F(TexturedScene, UndecodableImageWarns) {
  dir.file("bad.img", "PNG?");
  Scene s = load(scene("bad.img"));
  EXPECT_EQ(s.materials[0].albedo_texture.texture, -1);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("cannot be decoded (not a test image)"), std::string::npos) << warnings[0];
}

TEST_F(TexturedScene, ImageOutsideTheFolderIsRefused) {
  try {
    load(scene("../tex.img"));
    FAIL() << "loaded";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("'..' not allowed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pmj
