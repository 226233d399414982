// Writes small glTF 2.0 scenes for tests: triangle meshes with one double-sided Lambertian material each, an
// optional camera, the buffer embedded as a data URI. The JSON is kept as text so that
// tests can break it on purpose.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace pmj::test {

struct TestMaterial {
  glm::vec3 albedo;
  glm::vec3 emission;
  std::string albedo_image, emission_image;  // image URIs; empty: no texture
  int wrap;                                  // the textures' GL wrap mode

  TestMaterial(glm::vec3 albedo_ = glm::vec3(0.5f), glm::vec3 emission_ = glm::vec3(0.0f),
               std::string albedo_image_ = {}, std::string emission_image_ = {}, int wrap_ = 10497 /* REPEAT */)
      : albedo(albedo_), emission(emission_), albedo_image(std::move(albedo_image_)),
        emission_image(std::move(emission_image_)), wrap(wrap_) {}
};

struct TestMesh {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  uint32_t material = 0;
  std::vector<glm::vec2> uvs;  // TEXCOORD_0 when not empty
  // Keyframes (time, translation) of the mesh's node, linearly interpolated; none: static.
  std::vector<std::pair<float, glm::vec3>> translation_keys = {};
  std::vector<glm::vec4> colours = {};  // COLOR_0 (float RGBA) when not empty
};

struct TestCamera {
  glm::vec3 position{0, 0, 3};
  float yfov = 0.6f;
  float aperture_radius = 0, focus_distance = 3;
  float shutter_open = 0, shutter_close = 0;  // written as extras.shutter when they differ
  std::vector<std::pair<float, glm::vec3>> translation_keys = {};  // as for meshes
};

// A KHR_lights_punctual light (its JSON object, as the extension writes it) on a node of its
// own at `position`, turned by the quaternion `rotation` (x, y, z, w).
struct TestLight {
  std::string json;
  glm::vec3 position{0.0f};
  glm::vec4 rotation{0, 0, 0, 1};
};

inline std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = uint32_t(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= uint32_t(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= bytes[i + 2];
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? alphabet[v & 63] : '=';
  }
  return out;
}

// The glTF JSON of the scene (camera looking down -z from its position).
inline std::string gltf_json(const std::vector<TestMesh>& meshes, const std::vector<TestMaterial>& materials,
                             const TestCamera* camera, const std::vector<TestLight>& lights = {}) {
  std::vector<unsigned char> buffer;
  auto append = [&](const void* data, size_t n) {
    auto* p = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), p, p + n);
  };
  std::ostringstream views, accessors, mesh_json, nodes, channels, samplers_json;
  int view = 0, accessor = 0, animated = 0;
  // A LINEAR translation animation of node `node` (nothing for no keys).
  auto animate = [&](const std::vector<std::pair<float, glm::vec3>>& keys, int node) {
    if (keys.empty()) return;
    std::vector<float> times;
    std::vector<glm::vec3> values;
    for (auto [t, v] : keys) times.push_back(t), values.push_back(v);
    size_t times_offset = buffer.size();
    append(times.data(), times.size() * sizeof(float));
    size_t values_offset = buffer.size();
    append(values.data(), values.size() * sizeof(glm::vec3));
    views << R"(,{"buffer":0,"byteOffset":)" << times_offset << R"(,"byteLength":)" << times.size() * 4 << "}"
          << R"(,{"buffer":0,"byteOffset":)" << values_offset << R"(,"byteLength":)" << values.size() * 12 << "}";
    accessors << R"(,{"bufferView":)" << view << R"(,"componentType":5126,"count":)" << times.size()
              << R"(,"type":"SCALAR","min":[)" << times.front() << R"(],"max":[)" << times.back() << "]}"
              << R"(,{"bufferView":)" << view + 1 << R"(,"componentType":5126,"count":)" << values.size()
              << R"(,"type":"VEC3"})";
    channels << (animated ? "," : "") << R"({"sampler":)" << animated << R"(,"target":{"node":)" << node
             << R"(,"path":"translation"}})";
    samplers_json << (animated ? "," : "") << R"({"input":)" << accessor << R"(,"output":)" << accessor + 1
                  << R"(,"interpolation":"LINEAR"})";
    view += 2, accessor += 2, ++animated;
  };
  for (size_t m = 0; m < meshes.size(); ++m) {
    const auto& mesh = meshes[m];
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (auto p : mesh.positions)  // bad-input tests put non-finite values in on purpose
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) lo = glm::min(lo, p), hi = glm::max(hi, p);
    size_t offset = buffer.size();
    append(mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
    size_t index_offset = buffer.size();
    append(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
    views << (m ? "," : "") << R"({"buffer":0,"byteOffset":)" << offset << R"(,"byteLength":)"
          << mesh.positions.size() * sizeof(glm::vec3) << "},"
          << R"({"buffer":0,"byteOffset":)" << index_offset << R"(,"byteLength":)"
          << mesh.indices.size() * sizeof(uint32_t) << "}";
    accessors << (m ? "," : "") << R"({"bufferView":)" << view << R"(,"componentType":5126,"count":)"
              << mesh.positions.size() << R"(,"type":"VEC3","min":[)" << lo.x << "," << lo.y << "," << lo.z
              << R"(],"max":[)" << hi.x << "," << hi.y << "," << hi.z << "]},"
              << R"({"bufferView":)" << view + 1 << R"(,"componentType":5125,"count":)" << mesh.indices.size()
              << R"(,"type":"SCALAR"})";
    int position = accessor, indices = accessor + 1;
    view += 2, accessor += 2;
    // A float vertex attribute in a view of its own, named in the primitive's attributes.
    std::string extra_attributes;
    auto attribute = [&](const char* name, const float* data, size_t count, int components, const char* type) {
      const size_t offset = buffer.size(), bytes = count * components * sizeof(float);
      append(data, bytes);
      views << R"(,{"buffer":0,"byteOffset":)" << offset << R"(,"byteLength":)" << bytes << "}";
      accessors << R"(,{"bufferView":)" << view << R"(,"componentType":5126,"count":)" << count
                << R"(,"type":")" << type << R"("})";
      extra_attributes += std::string(R"(,")") + name + R"(":)" + std::to_string(accessor);
      ++view, ++accessor;
    };
    if (!mesh.uvs.empty()) attribute("TEXCOORD_0", &mesh.uvs[0].x, mesh.uvs.size(), 2, "VEC2");
    if (!mesh.colours.empty()) attribute("COLOR_0", &mesh.colours[0].x, mesh.colours.size(), 4, "VEC4");
    mesh_json << (m ? "," : "") << R"({"primitives":[{"attributes":{"POSITION":)" << position << extra_attributes
              << R"(},"indices":)" << indices << R"(,"material":)" << mesh.material << "}]}";
    nodes << (m ? "," : "") << R"({"name":"mesh)" << m << R"(","mesh":)" << m << "}";
    animate(mesh.translation_keys, int(m));
  }
  if (camera) animate(camera->translation_keys, int(meshes.size()));
  // glTF keeps emissiveFactor in [0,1]: the largest component goes into the strength.
  // Every image gets its own texture and sampler.
  std::ostringstream material_json, images, textures, samplers;
  int texture_count = 0;
  auto texture = [&](const std::string& uri, int wrap) {
    images << (texture_count ? "," : "") << R"({"uri":")" << uri << R"("})";
    samplers << (texture_count ? "," : "") << R"({"wrapS":)" << wrap << R"(,"wrapT":)" << wrap << "}";
    textures << (texture_count ? "," : "") << R"({"source":)" << texture_count << R"(,"sampler":)"
             << texture_count << "}";
    return texture_count++;
  };
  for (size_t i = 0; i < materials.size(); ++i) {
    const auto& mat = materials[i];
    float strength = std::max({mat.emission.x, mat.emission.y, mat.emission.z, 1.0f});
    glm::vec3 factor = mat.emission / strength;
    material_json << (i ? "," : "") << R"({"name":"material)" << i
                  << R"(","pbrMetallicRoughness":{"baseColorFactor":[)" << mat.albedo.x << "," << mat.albedo.y
                  << "," << mat.albedo.z << ",1]";
    if (!mat.albedo_image.empty())
      material_json << R"(,"baseColorTexture":{"index":)" << texture(mat.albedo_image, mat.wrap) << "}";
    material_json << R"(,"metallicFactor":0,"roughnessFactor":1},"emissiveFactor":[)" << factor.x << ","
                  << factor.y << "," << factor.z << "]";
    if (!mat.emission_image.empty())
      material_json << R"(,"emissiveTexture":{"index":)" << texture(mat.emission_image, mat.wrap) << "}";
    // Lambertian (glTF's dielectric without its specular layer), seen from both sides.
    material_json << R"(,"doubleSided":true,"extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":)" << strength
                  << R"(},"KHR_materials_specular":{"specularFactor":0}}})";
  }
  std::ostringstream json;
  json.precision(9);
  json << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[)";
  for (size_t m = 0; m < meshes.size(); ++m) json << (m ? "," : "") << m;
  if (camera) json << (meshes.empty() ? "" : ",") << meshes.size();
  const size_t first_light_node = meshes.size() + (camera ? 1 : 0);
  for (size_t i = 0; i < lights.size(); ++i) json << (first_light_node + i ? "," : "") << first_light_node + i;
  json << "]}],";
  json << R"("nodes":[)" << nodes.str();
  if (camera)
    json << (meshes.empty() ? "" : ",") << R"({"name":"camera","camera":0,"translation":[)" << camera->position.x
         << "," << camera->position.y << "," << camera->position.z << R"(],"extras":{"aperture_radius":)"
         << camera->aperture_radius << R"(,"focus_distance":)" << camera->focus_distance
         << (camera->shutter_close > camera->shutter_open
                 ? R"(,"shutter":[)" + std::to_string(camera->shutter_open) + "," + std::to_string(camera->shutter_close) + "]"
                 : std::string())
         << "}}";
  for (size_t i = 0; i < lights.size(); ++i) {
    const TestLight& l = lights[i];
    json << (first_light_node + i ? "," : "") << R"({"name":"light)" << i << R"(","translation":[)" << l.position.x << ","
         << l.position.y << "," << l.position.z << R"(],"rotation":[)" << l.rotation.x << "," << l.rotation.y << ","
         << l.rotation.z << "," << l.rotation.w << R"(],"extensions":{"KHR_lights_punctual":{"light":)" << i << "}}}";
  }
  json << "],";
  if (!lights.empty()) {
    json << R"("extensions":{"KHR_lights_punctual":{"lights":[)";
    for (size_t i = 0; i < lights.size(); ++i) json << (i ? "," : "") << lights[i].json;
    json << "]}},";
  }
  if (camera)
    json << R"("cameras":[{"type":"perspective","perspective":{"yfov":)" << camera->yfov
         << R"(,"aspectRatio":1,"znear":0.01}}],)";
  json << R"("meshes":[)" << mesh_json.str() << "],";
  if (animated)
    json << R"("animations":[{"channels":[)" << channels.str() << R"(],"samplers":[)" << samplers_json.str() << "]}],";
  json << R"("materials":[)" << material_json.str() << "],";
  if (texture_count)
    json << R"("images":[)" << images.str() << R"(],"textures":[)" << textures.str() << R"(],"samplers":[)"
         << samplers.str() << "],";
  json << R"("extensionsUsed":["KHR_materials_emissive_strength","KHR_materials_specular")"
       << (lights.empty() ? "" : R"(,"KHR_lights_punctual")")
       << "],";
  json << R"("accessors":[)" << accessors.str() << "],";
  json << R"("bufferViews":[)" << views.str() << "],";
  json << R"("buffers":[{"byteLength":)" << buffer.size()
       << R"(,"uri":"data:application/octet-stream;base64,)" << base64(buffer) << R"("}]})";
  return json.str();
}

// A fresh directory under the system's temporary folder, removed with the object.
class TemporaryDirectory {
 public:
  explicit TemporaryDirectory(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("pmjtrace-test-" + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TemporaryDirectory() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name, const std::string& contents) const {
    std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << contents;
    return p;
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A closed UV sphere whose faces point inwards (their front side sees the centre).
inline TestMesh inward_sphere(float radius, int rings, int segments, uint32_t material) {
  TestMesh mesh{};
  mesh.material = material;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s) {
      float theta = 3.14159265f * r / rings, phi = 6.2831853f * s / segments;
      mesh.positions.push_back(radius * glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                                                  std::sin(theta) * std::sin(phi)));
    }
  auto at = [&](int r, int s) { return uint32_t(r * (segments + 1) + s); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      // (a, b, c) and (b, d, c) would face outwards; the reverse order faces in.
      uint32_t a = at(r, s), b = at(r, s + 1), c = at(r + 1, s), d = at(r + 1, s + 1);
      if (r > 0) mesh.indices.insert(mesh.indices.end(), {a, c, b});
      if (r < rings - 1) mesh.indices.insert(mesh.indices.end(), {b, c, d});
    }
  return mesh;
}

}  // namespace pmj::test
