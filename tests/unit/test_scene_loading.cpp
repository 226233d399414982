// glTF loading: what a scene becomes, and a clear error or warning for every bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/gltf_scene.h"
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
  void expect_error(const std::string& json, const std::string& expected) {
    std::string path = dir.file("bad.gltf", json);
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

TEST_F(SceneLoading, NoLight) {
  auto meshes = lit_floor();
  meshes[1].material = 0;
  expect_error(test::gltf_json(meshes, floor_and_light, &camera), "no emissive material");
}

TEST_F(SceneLoading, AccessorPastItsBufferView) {
  expect_error(replaced(good_json(), R"("count":4,"type":"VEC3")", R"("count":40,"type":"VEC3")"),
               "runs past the end of bufferView");
}

TEST_F(SceneLoading, MissingMaterial) {
  expect_error(replaced(good_json(), R"("material":1})", R"("material":7})"), "material 7 does not exist");
}

TEST_F(SceneLoading, NodeCycle) {
  expect_error(replaced(good_json(), R"({"name":"mesh1","mesh":1})", R"({"name":"mesh1","mesh":1,"children":[1]})"),
               "cycle");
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

}  // namespace
}  // namespace pmj
