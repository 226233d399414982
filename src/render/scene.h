// The renderer's view of a scene: world-space triangles with their materials, the emitters
// among them, and the camera. Built from glTF by gltf_scene.cpp; nothing here knows glTF.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "render/texture.h"

namespace pmj {

// A texture reference: which texture, through which set of texture coordinates.
struct TextureSlot {
  int texture = -1;  // none
  int uv_set = 0;
};

struct Material {
  std::string name;
  glm::vec3 albedo{0.8f};    // Lambertian reflectance (glTF base colour factor)
  glm::vec3 emission{0.0f};  // emitted radiance of the front face (factor x strength)
  TextureSlot albedo_texture, emission_texture;  // multiply the factors
  bool emissive() const { return emission.x > 0 || emission.y > 0 || emission.z > 0; }
};

// One triangle mesh in world space. Normals are optional shading normals, one per vertex;
// uvs holds the texture coordinate sets the materials use (uvs[set][vertex]).
//
// A moving mesh also has its vertices (and normals) at K >= 2 times spread evenly over the
// shutter, steps[0] being `positions`; in between they move linearly, as Embree's motion
// blur interpolates them. Time is normalised: 0 at shutter open, 1 at close.
struct Mesh {
  std::string name;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::uvec3> triangles;
  uint32_t material = 0;
  std::vector<std::vector<glm::vec2>> uvs;
  std::vector<std::vector<glm::vec3>> steps, normal_steps;  // empty when static

  bool moving() const { return !steps.empty(); }
  glm::vec3 vertex(uint32_t i, float time) const {
    return steps.empty() ? positions[i] : at_time(steps, i, time);
  }
  glm::vec3 normal(uint32_t i, float time) const {
    return normal_steps.empty() ? normals[i] : at_time(normal_steps, i, time);
  }

 private:
  static glm::vec3 at_time(const std::vector<std::vector<glm::vec3>>& steps, uint32_t i, float time) {
    float x = time * float(steps.size() - 1);
    size_t k = std::min(size_t(x), steps.size() - 2);
    float f = x - float(k);
    return (1 - f) * steps[k][i] + f * steps[k + 1][i];
  }
};

// A thin-lens camera looking down its local -z, +y up (glTF convention). A moving camera
// also has its frame at the mesh motion steps over the shutter.
struct Camera {
  glm::mat4 to_world{1.0f};
  float yfov = 0.8f;             // vertical field of view, radians
  float aspect = 0.0f;           // width over height; 0: not given
  float aperture_radius = 0.0f;  // 0: pinhole
  float focus_distance = 1.0f;   // along the view axis
  std::vector<glm::mat4> steps;  // empty when static

  // The frame at normalised shutter time t: interpolated between steps, re-orthonormalised.
  glm::mat4 frame(float time) const {
    if (steps.empty()) return to_world;
    float x = time * float(steps.size() - 1);
    size_t k = std::min(size_t(x), steps.size() - 2);
    float f = x - float(k);
    glm::mat4 m = (1 - f) * steps[k] + f * steps[k + 1];
    glm::vec3 ex = glm::normalize(glm::vec3(m[0]));
    glm::vec3 ey = glm::normalize(glm::vec3(m[1]) - glm::dot(glm::vec3(m[1]), ex) * ex);
    return glm::mat4(glm::vec4(ex, 0), glm::vec4(ey, 0), glm::vec4(glm::cross(ex, ey), 0), m[3]);
  }
};

struct Scene {
  std::string source;        // the file it came from, for messages and metadata
  std::string content_hash;  // of its files' bytes (render/gltf_file.h)
  float shutter_open = 0, shutter_close = 0;  // animation time, seconds
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  Camera camera;
  glm::vec3 bounds_min{0.0f}, bounds_max{0.0f};

  bool moving() const {
    for (const Mesh& m : meshes)
      if (m.moving()) return true;
    return !camera.steps.empty();
  }
};

// A material colour (factor times texture) at barycentrics (u, v) of a triangle.
inline glm::vec3 surface_colour(const Scene& scene, const Mesh& mesh, glm::uvec3 tri, float u, float v,
                                glm::vec3 factor, TextureSlot slot) {
  if (slot.texture < 0) return factor;
  const auto& uv = mesh.uvs[slot.uv_set];
  glm::vec2 st = (1 - u - v) * uv[tri.x] + u * uv[tri.y] + v * uv[tri.z];
  return factor * scene.textures[slot.texture].lookup(st);
}

}  // namespace pmj
