// glTF loading: what a scene becomes, and a clear error or warning for every bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/geometry.h"
#include "render/gltf_scene.h"
#include "render/scene_lighting.h"
#include "support/gltf_builder.h"

namespace pmj {
namespace {

using test::TestMaterial;
using test::TestMesh;

// A unit quad light above a floor: the smallest scene that loads.
std::vector<TestMesh> lit_floor() {
  TestMesh floor{{{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}}, {0, 2, 1, 0, 3, 2}, 0, {}};
  TestMesh light{{{-0.5f, 1, -0.5f}, {0.5f, 1, -0.5f}, {0.5f, 1, 0.5f}, {-0.5f, 1, 0.5f}}, {0, 1, 2, 0, 2, 3}, 1, {}};
  return {floor, light};
}
const std::vector<TestMaterial> floor_and_light = {{glm::vec3(0.5f), glm::vec3(0)}, {glm::vec3(0), glm::vec3(4)}};

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in the JSON";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class SceneLoading : public testing::Test {
 protected:
  test::TemporaryDirectory dir{"loading"};
  std::vector<std::string> warnings;
  test::TestCamera camera;

  std::string good_json() { return test::gltf_json(lit_floor(), floor_and_light, &camera); }
  Scene load_text(const std::string& json, const std::string& name = "scene.gltf") {
    return load_gltf_scene(dir.file(name, json), {}, warnings);
  }
  // Loading fails with a SceneError whose message names the file and contains `expected`.
  void expect_error(const std::string& json, const std::string& expected) { expect_error_in("bad.gltf", json, expected); }
  void expect_error_in(const std::string& name, const std::string& contents, const std::string& expected) {
    std::string path = dir.file(name, contents);
    try {
      load_gltf_scene(path, {}, warnings);
      ADD_FAILURE() << "loaded without error; expected '" << expected << "'";
    } catch (const SceneError& e) {
      std::string message = e.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      EXPECT_NE(message.find(expected), std::string::npos) << message;
    }
  }
  bool warned(const std::string& text) const {
    for (const auto& w : warnings)
      if (w.find(text) != std::string::npos) return true;
    return false;
  }
};

TEST_F(SceneLoading, AGoodSceneBecomesWorldSpaceTrianglesAndACamera) {
  Scene scene = load_text(good_json());
  ASSERT_EQ(scene.meshes.size(), 2u);
  EXPECT_EQ(scene.meshes[0].triangles.size(), 2u);
  EXPECT_TRUE(scene.materials[scene.meshes[1].material].emissive());
  EXPECT_FLOAT_EQ(scene.materials[scene.meshes[1].material].emission.x, 4.0f);
  EXPECT_FLOAT_EQ(scene.camera.to_world[3].z, 3.0f);
  EXPECT_TRUE(warnings.empty());
}

TEST_F(SceneLoading, NodeTransformsApply) {
  std::string json = replaced(good_json(), R"({"name":"mesh1","mesh":1})",
                              R"({"name":"mesh1","mesh":1,"translation":[0,2,0],"scale":[2,1,2]})");
  Scene scene = load_text(json);
  EXPECT_FLOAT_EQ(scene.meshes[1].positions[0].y, 3.0f);
  EXPECT_FLOAT_EQ(scene.meshes[1].positions[0].x, -1.0f);
}

TEST_F(SceneLoading, MissingFile) {
  EXPECT_THROW(load_gltf_scene((dir.path() / "none.gltf").string(), {}, warnings), SceneError);
}

TEST_F(SceneLoading, MalformedJson) { expect_error("{\"asset\": {\"version\": \"2.0\"", "not a valid glTF file"); }

TEST_F(SceneLoading, NonFiniteVertex) {
  auto meshes = lit_floor();
  meshes[0].positions[2].y = std::numeric_limits<float>::quiet_NaN();
  expect_error(test::gltf_json(meshes, floor_and_light, &camera), "element 2 is not finite");
}

TEST_F(SceneLoading, IndexBeyondTheVertices) {
  auto meshes = lit_floor();
  meshes[0].indices[4] = 4;
  expect_error(test::gltf_json(meshes, floor_and_light, &camera), "index 4 at 4 is not below the vertex count 4");
}

// A scene that brings no light is lit by a constant white environment, with one warning,
// or refused when the default light is turned off.
TEST_F(SceneLoading, NoLightGetsTheDefaultEnvironment) {
  auto meshes = lit_floor();
  meshes[1].material = 0;
  const std::string path = dir.file("dark.gltf", test::gltf_json(meshes, floor_and_light, &camera));
  Scene scene = load_gltf_scene(path, {}, warnings);
  EXPECT_FALSE(scene.lit());
  light_scene(scene, {}, warnings);
  ASSERT_TRUE(scene.environment);
  EXPECT_TRUE(scene.environment->constant());
  EXPECT_EQ(scene.environment->texels[0], default_environment_radiance);
  EXPECT_TRUE(warned("dark.gltf: the scene has no light: rendering it under a constant white environment"));
  EXPECT_EQ(environment_description(scene), "default constant 1,1,1");

  Scene refused = load_gltf_scene(path, {}, warnings);
  LightingOptions strict;
  strict.default_light = false;
  try {
    light_scene(refused, strict, warnings);
    ADD_FAILURE() << "lit without a light";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("dark.gltf: the scene has no light"), std::string::npos) << e.what();
  }
  // A scene with a light of its own gets no environment.
  Scene lit = load_text(good_json());
  light_scene(lit, strict, warnings);
  EXPECT_FALSE(lit.environment);
  EXPECT_EQ(environment_description(lit), "none");
}

// KHR_lights_punctual: each light as the extension defines it, placed by its node (a spot
// and a directional light shine along the node's -z).
TEST_F(SceneLoading, PunctualLights) {
  auto meshes = lit_floor();
  meshes[1].material = 0;
  const float half = std::sqrt(0.5f);  // a quarter turn about +x takes -z to -y: straight down
  const std::vector<test::TestLight> lights = {
      {R"({"type":"point","color":[1,0.5,0.25],"intensity":8,"range":5})", {0, 2, 0}},
      {R"({"type":"spot","intensity":3,"spot":{"innerConeAngle":0.2,"outerConeAngle":0.6}})", {1, 3, 0},
       {-half, 0, 0, half}},
      {R"({"type":"directional","color":[0.5,0.5,0.5],"intensity":2})", {0, 0, 0}, {-half, 0, 0, half}}};
  Scene scene = load_text(test::gltf_json(meshes, floor_and_light, &camera, lights));
  EXPECT_TRUE(scene.lit());
  ASSERT_EQ(scene.punctual_lights.size(), 3u);
  const PunctualLight& point = scene.punctual_lights[0];
  EXPECT_EQ(point.type, PunctualLight::Type::point);
  EXPECT_EQ(point.intensity, glm::vec3(8, 4, 2));
  EXPECT_EQ(point.range, 5.0f);
  EXPECT_EQ(point.position(0), glm::vec3(0, 2, 0));
  const PunctualLight& spot = scene.punctual_lights[1];
  EXPECT_EQ(spot.type, PunctualLight::Type::spot);
  EXPECT_EQ(spot.intensity, glm::vec3(3));  // color defaults to white
  EXPECT_FLOAT_EQ(spot.cos_inner, std::cos(0.2f));
  EXPECT_FLOAT_EQ(spot.cos_outer, std::cos(0.6f));
  EXPECT_NEAR(glm::distance(spot.direction(0), glm::vec3(0, -1, 0)), 0, 1e-6);
  const PunctualLight& sun = scene.punctual_lights[2];
  EXPECT_EQ(sun.type, PunctualLight::Type::directional);
  EXPECT_EQ(sun.intensity, glm::vec3(1));
  EXPECT_NEAR(glm::distance(sun.direction(0), glm::vec3(0, -1, 0)), 0, 1e-6);
  EXPECT_FALSE(warned("KHR_lights_punctual")) << "the extension is supported";
}

TEST_F(SceneLoading, BadPunctualLights) {
  auto with_light = [&](const std::string& light) {
    return test::gltf_json(lit_floor(), floor_and_light, &camera, {{light, {0, 2, 0}}});
  };
  expect_error(with_light(R"({"type":"area"})"), "KHR_lights_punctual light 0: type 'area' is not point, spot or directional");
  expect_error(with_light(R"({"type":"point","intensity":-1})"), "intensity must be finite and non-negative");
  expect_error(with_light(R"({"type":"point","color":[1,-1,1]})"), "color: components must be finite and non-negative");
  expect_error(with_light(R"({"type":"point","intensity":1e39})"), "color times intensity is not finite");
  expect_error(with_light(R"({"type":"spot","spot":{"innerConeAngle":0.7,"outerConeAngle":0.6}})"),
               "spot needs 0 <= innerConeAngle < outerConeAngle <= pi/2");
  expect_error(replaced(with_light(R"({"type":"point"})"), R"("KHR_lights_punctual":{"light":0})",
                        R"("KHR_lights_punctual":{"light":3})"),
               "KHR_lights_punctual: light 3 does not exist");
}

TEST_F(SceneLoading, AccessorPastItsBufferView) {
  expect_error(replaced(good_json(), R"("count":4,"type":"VEC3")", R"("count":40,"type":"VEC3")"),
               "run past the 48 bytes of bufferView 0");
}

TEST_F(SceneLoading, MissingMaterial) {
  expect_error(replaced(good_json(), R"("material":1})", R"("material":7})"), "material 7 does not exist");
}

// alphaMode and doubleSided as glTF defines them: opaque and single-sided by default, MASK
// with its cutoff (0.5 unless given), BLEND as MASK at 0.5; none of them warns.
TEST_F(SceneLoading, AlphaModesAndSidedness) {
  // The floor's material: its base colour alpha set to `alpha`, "doubleSided":true replaced.
  auto floor_json = [&](const std::string& alpha, const std::string& sides) {
    return replaced(replaced(good_json(), R"("baseColorFactor":[0.5,0.5,0.5,1])",
                             R"("baseColorFactor":[0.5,0.5,0.5,)" + alpha + "]"),
                    R"("doubleSided":true,)", sides);
  };
  auto floor_of = [&](const std::string& json) {
    const Scene scene = load_text(json);
    return scene.materials[scene.meshes[0].material];
  };
  const Material written = floor_of(good_json());
  EXPECT_TRUE(written.double_sided);
  EXPECT_FALSE(written.masked);
  const Material plain = floor_of(floor_json("0.25", ""));
  EXPECT_FALSE(plain.double_sided);
  EXPECT_FALSE(plain.masked);  // OPAQUE: alpha is not read
  const Material mask = floor_of(floor_json("0.25", R"("alphaMode":"MASK","alphaCutoff":0.3,)"));
  EXPECT_TRUE(mask.masked);
  EXPECT_FLOAT_EQ(mask.alpha, 0.25f);
  EXPECT_FLOAT_EQ(mask.alpha_cutoff, 0.3f);
  EXPECT_FLOAT_EQ(floor_of(floor_json("1", R"("alphaMode":"MASK",)")).alpha_cutoff, 0.5f);
  const Material blend = floor_of(floor_json("0.75", R"("alphaMode":"BLEND","alphaCutoff":0.1,"doubleSided":true,)"));
  EXPECT_TRUE(blend.masked);
  EXPECT_TRUE(blend.double_sided);
  EXPECT_FLOAT_EQ(blend.alpha, 0.75f);
  EXPECT_FLOAT_EQ(blend.alpha_cutoff, 0.5f);  // BLEND cuts at 0.5, whatever alphaCutoff says
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  expect_error(floor_json("1", R"("alphaMode":"SCREEN",)"),
               "material 0 'material0': alphaMode must be OPAQUE, MASK or BLEND, not 'SCREEN'");
  expect_error(floor_json("1", R"("alphaMode":"MASK","alphaCutoff":-1,)"), "alphaCutoff must be non-negative");
  expect_error(floor_json("1.5", R"("alphaMode":"MASK",)"), "baseColorFactor alpha: must be in [0, 1]");
}

// KHR_materials_ior sets the dielectric's index (1.5 by default; 0, the extension's infinite
// index, is kept as 0, whose f0 is 1); an index in (0, 1) is refused.
TEST_F(SceneLoading, IndexOfRefraction) {
  auto floor_of = [&](const std::string& ior) {
    const Scene scene = load_text(replaced(good_json(), R"("KHR_materials_specular":{"specularFactor":0}})",
                                           R"("KHR_materials_specular":{"specularFactor":0},"KHR_materials_ior":)" + ior + "}"));
    return scene.materials[scene.meshes[0].material];
  };
  EXPECT_FLOAT_EQ(load_text(good_json()).materials[0].ior, 1.5f);
  EXPECT_FLOAT_EQ(floor_of(R"({"ior":1.33})").ior, 1.33f);
  EXPECT_FLOAT_EQ(floor_of(R"({"ior":0})").ior, 0.0f);
  EXPECT_FLOAT_EQ(floor_of("{}").ior, 1.5f);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  expect_error(replaced(good_json(), R"("KHR_materials_specular":{"specularFactor":0}})",
                        R"("KHR_materials_specular":{"specularFactor":0},"KHR_materials_ior":{"ior":0.5}})"),
               "KHR_materials_ior: ior must be 0 or in [1, 1e6], not 0.5");
}

// COLOR_0 multiplies the base colour and its alpha: read as given, clamped to [0, 1], and
// interpolated over the triangle.
TEST_F(SceneLoading, VertexColours) {
  auto meshes = lit_floor();
  meshes[0].colours = {{0.5f, 0.25f, 1.0f, 1.0f}, {2.0f, 0.0f, 0.0f, 0.5f}, {0, 0, 0, 0}, {1, 1, 1, 1}};
  const Scene scene = load_text(test::gltf_json(meshes, floor_and_light, &camera));
  const Mesh& floor = scene.meshes[0];
  ASSERT_EQ(floor.colours.size(), 4u);
  EXPECT_EQ(floor.colours[0], glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
  EXPECT_EQ(floor.colours[1], glm::vec4(1.0f, 0.0f, 0.0f, 0.5f));  // clamped
  EXPECT_TRUE(scene.meshes[1].colours.empty());
  const glm::uvec3 tri = floor.triangles[0];
  const glm::vec3 expected = 0.5f * glm::vec3((floor.colours[tri.x] + floor.colours[tri.y]) * 0.5f);
  const glm::vec3 base = base_colour(scene, floor, tri, 0.5f, 0.0f);
  EXPECT_NEAR(base.x, expected.x, 1e-6f);
  EXPECT_NEAR(base.y, expected.y, 1e-6f);
  EXPECT_NEAR(base.z, expected.z, 1e-6f);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

TEST_F(SceneLoading, NodeThatIsItsOwnChild) {
  expect_error(replaced(good_json(), R"({"name":"mesh1","mesh":1})", R"({"name":"mesh1","mesh":1,"children":[1]})"),
               "node 1 lists itself as a child");
}

TEST_F(SceneLoading, UnsupportedPrimitiveModeIsSkippedWithAWarning) {
  Scene scene = load_text(replaced(good_json(), R"("material":0})", R"("material":0,"mode":1})"));
  EXPECT_EQ(scene.meshes.size(), 1u);
  EXPECT_TRUE(warned("primitive mode 1 is not supported")) << (warnings.empty() ? "" : warnings[0]);
}

TEST_F(SceneLoading, ZeroAreaTrianglesAreDroppedWithAWarning) {
  auto meshes = lit_floor();
  meshes[0].indices.insert(meshes[0].indices.end(), {0, 1, 1});
  Scene scene = load_text(test::gltf_json(meshes, floor_and_light, &camera));
  EXPECT_EQ(scene.meshes[0].triangles.size(), 2u);
  EXPECT_TRUE(warned("1 zero-area triangles dropped"));
}

TEST_F(SceneLoading, UnknownCameraName) {
  std::string path = dir.file("scene.gltf", good_json());
  try {
    SceneLoadOptions options;
    options.camera = "nonesuch";
    load_gltf_scene(path, options, warnings);
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("no camera named 'nonesuch'"), std::string::npos) << e.what();
  }
}

TEST_F(SceneLoading, NoCameraFramesTheBounds) {
  Scene scene = load_gltf_scene(dir.file("scene.gltf", test::gltf_json(lit_floor(), floor_and_light, nullptr)), {},
                                warnings);
  EXPECT_TRUE(warned("no camera"));
  EXPECT_GT(scene.camera.to_world[3].z, 1.0f);  // in front of the scene, looking at it
}

// External buffers: only relative files inside the scene's folder.
class ExternalBuffers : public SceneLoading {
 protected:
  // The good scene with its buffer moved to a file named by `uri`.
  std::string with_buffer_uri(const std::string& uri) {
    std::string json = good_json();
    size_t start = json.find("data:application/octet-stream;base64,");
    size_t end = json.find('"', start);
    return json.substr(0, start) + uri + json.substr(end);
  }
};

TEST_F(ExternalBuffers, ParentFolderEscapeIsRefused) {
  expect_error(with_buffer_uri("../secret.bin"), "'..' not allowed in '../secret.bin'");
}
TEST_F(ExternalBuffers, AbsolutePathIsRefused) {
  expect_error(with_buffer_uri("/etc/passwd"), "absolute path not allowed");
}
TEST_F(ExternalBuffers, OtherSchemesAreRefused) {
  expect_error(with_buffer_uri("https://example.com/a.bin"), "URI scheme not allowed");
}
TEST_F(ExternalBuffers, ShellSyntaxIsNotExpanded) {
  // wordexp would turn this into a home-folder path; used literally it does not exist.
  expect_error(with_buffer_uri("~/$(touch pwned).bin"), "not a valid glTF file");
  EXPECT_FALSE(std::filesystem::exists("pwned"));
}

// Hostile files: each class of input that once crashed, aborted, hung or read out of bounds.
class HostileScene : public SceneLoading {
 protected:
  // The good scene's JSON with its first accessor (the floor's POSITION) given `extra`
  // properties, e.g. a byteOffset.
  std::string with_first_accessor(const std::string& extra) {
    return replaced(good_json(), R"("accessors":[{"bufferView":0,)", R"("accessors":[{"bufferView":0,)" + extra + ",");
  }
  std::string with_first_node(const std::string& extra) {
    return replaced(good_json(), R"({"name":"mesh0","mesh":0)", R"({"name":"mesh0","mesh":0,)" + extra);
  }
};

TEST_F(HostileScene, AccessorOffsetsThatWrapAreRefused) {
  expect_error(with_first_accessor(R"("byteOffset":18446744073709551608)"), "run past");
  expect_error(with_first_accessor(R"("byteOffset":18446744073709551604)"), "run past");
}

TEST_F(HostileScene, ViewsPastTheirBufferAreRefused) {
  expect_error(replaced(good_json(), R"("bufferViews":[{"buffer":0,"byteOffset":0,)", R"("bufferViews":[{"buffer":0,"byteOffset":1073741824,)"),
               "bufferView 0");
  std::string json = good_json();
  const size_t at = json.find(R"("byteLength":)", json.find(R"("bufferViews")"));
  json.replace(at, json.find_first_of(",}", at) - at, R"("byteLength":18446744073709551615)");
  expect_error(json, "bufferView 0");
}

TEST_F(HostileScene, HugeCountsAreRefusedBeforeAllocating) {
  std::string json = good_json();
  const size_t at = json.find(R"("count":)", json.find(R"("accessors")"));
  json.replace(at, json.find_first_of(",}", at) - at, R"("count":2147483648)");
  expect_error(json, "run past");
}

TEST_F(HostileScene, ANodeWithTwoParentsIsRefused) {
  // Node 0 lists node 1 twice: a chain of such nodes doubles its instances at every level.
  expect_error(with_first_node(R"("children":[1,1])"), "has two parents");
  expect_error(with_first_node(R"("children":[1])"), "is also a child of node 0");
}

TEST_F(HostileScene, DeepJsonIsRefusedBeforeParsing) {
  const std::string deep = std::string(30000, '[') + std::string(30000, ']');
  expect_error(with_first_node(R"("extras":{"a":)" + deep + "}"), "nests deeper than");
}

TEST_F(HostileScene, CamerasThatGiveNoFiniteRaysAreRefused) {
  auto with_camera = [&](const std::string& extra) {
    return replaced(good_json(), R"({"name":"camera","camera":0,)", R"({"name":"camera","camera":0,)" + extra + ",");
  };
  expect_error(with_camera(R"("scale":[0,0,0])"), "zero or non-finite scale");
  expect_error(with_camera(R"("matrix":[0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1])"), "zero or non-finite scale");
  expect_error(replaced(good_json(), R"("translation":[0,0,3])", R"("translation":[0,0,2e18])"),
               "beyond the 1e+18 units");
  expect_error(replaced(good_json(), R"("aperture_radius":0)", R"("aperture_radius":1e30)"), "aperture_radius");
  // A tiny scale is no scale, and a zero quaternion no rotation: the camera keeps a frame.
  EXPECT_NO_THROW(load_text(with_camera(R"("scale":[1e-30,1e-30,1e-30])")));
  EXPECT_NO_THROW(load_text(with_camera(R"("rotation":[0,0,0,0])")));
}

TEST_F(HostileScene, GeometryBeyondWhatRaysReachIsRefused) {
  expect_error(with_first_node(R"("scale":[1e30,1e30,1e30])"), "beyond the 1e+18 units");
  expect_error(with_first_node(R"("matrix":[1e38,0,0,0,0,1e38,0,0,0,0,1e38,0,0,0,0,1])"), "node 0 'mesh0'");
}

TEST_F(HostileScene, HugeTrianglesKeepTheirNormal) {
  // Edges of 1e10: the cross product's square overflows float.
  Scene scene = load_text(with_first_node(R"("scale":[1e10,1,1e10])"));
  const Mesh& floor = scene.meshes[0];
  const glm::uvec3 t = floor.triangles[0];
  const glm::vec3 n = face_normal(floor.positions[t.x], floor.positions[t.y], floor.positions[t.z]);
  EXPECT_NEAR(std::abs(n.y), 1.0f, 1e-6f);
}

TEST_F(HostileScene, GltfOneAndRequiredExtensionsAreNamed) {
  expect_error(replaced(good_json(), R"("version":"2.0")", R"("version":"1.0")"), "glTF 1.0 is not supported");
  expect_error(replaced(good_json(), R"("asset":)", R"("extensionsRequired":["KHR_draco_mesh_compression"],"asset":)"),
               "KHR_draco_mesh_compression");
}

TEST_F(HostileScene, ADirectoryIsNotAScene) {
  std::filesystem::create_directories(dir.path() / "folder.gltf");
  try {
    load_gltf_scene((dir.path() / "folder.gltf").string(), {}, warnings);
    FAIL() << "a directory loaded";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST_F(HostileScene, GlbChunksAreCheckedAgainstTheFile) {
  auto glb = [](uint32_t declared_length, uint32_t bin_claim, size_t bin_bytes) {
    const std::string json = R"({"asset":{"version":"2.0"}} )";  // 28 bytes: 4-aligned
    std::string out = "glTF";
    auto word = [&](uint32_t v) { for (int k = 0; k < 4; ++k) out += char(v >> (8 * k) & 0xff); };
    word(2), word(declared_length), word(uint32_t(json.size())), word(0x4E4F534A);
    out += json;
    word(bin_claim), word(0x004E4942);
    out += std::string(bin_bytes, '\0');
    return out;
  };
  const uint32_t total = 12 + 8 + 28 + 8 + 8;
  expect_error_in("claims.glb", glb(total, 16, 8), "claims 16 bytes");
  expect_error_in("length.glb", glb(total + 8, 8, 8), "length of");
  expect_error_in("empty.glb", "", "fewer than a header");
}

}  // namespace
}  // namespace pmj
