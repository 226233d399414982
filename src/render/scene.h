// The renderer's view of a scene: world-space triangles with their materials, the lights
// (emissive triangles, punctual lights, an environment), and the camera. Built from glTF
// by gltf_scene.cpp; nothing here knows glTF.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "render/environment.h"
#include "render/texture.h"

namespace pmj {

// A texture reference: which texture, through which set of texture coordinates, and the
// affine map of KHR_texture_transform applied to them (on (u, v, 1)).
struct TextureSlot {
  int texture = -1;  // none
  int uv_set = 0;
  bool transformed = false;
  glm::mat3 transform{1.0f};
};

// glTF 2.0's metallic-roughness material (render/bsdf.h has its BRDF), with
// KHR_materials_specular's factors for the dielectric's specular layer. specular = 0 and
// metallic = 0 leave a Lambertian surface of reflectance `albedo`, as a material built here
// is by default; the glTF loader starts from glTF's own defaults (specular 1).
struct Material {
  std::string name;
  glm::vec3 albedo{0.8f};    // base colour factor
  float metallic = 0.0f, roughness = 1.0f;     // factors
  float specular = 0.0f;                       // KHR_materials_specular specularFactor
  glm::vec3 specular_colour{1.0f};             // its specularColorFactor
  float ior = 1.5f;                            // KHR_materials_ior
  glm::vec3 emission{0.0f};  // emitted radiance of the front face (factor x strength)
  // Multiply the factors: base colour and emission (sRGB), metallic (B) and roughness (G).
  TextureSlot albedo_texture, emission_texture, metallic_roughness_texture;
  // A tangent-space normal map (linear, 2 texel - 1), its x and y scaled by normal_scale.
  TextureSlot normal_texture;
  float normal_scale = 1.0f;
  // Cut-outs (glTF's alphaMode MASK, and BLEND taken as MASK at 0.5): the surface is not
  // there where base colour alpha (factor times texture) is below alpha_cutoff.
  bool masked = false;
  float alpha = 1.0f, alpha_cutoff = 0.5f;
  // Single-sided (glTF's doubleSided false): the camera does not see its back faces, as a
  // glTF viewer culls them; every other ray meets both faces, so that a one-sided shell still
  // casts shadows and keeps light out, as viewers' shadow maps do. Emission leaves the front
  // face only either way.
  bool double_sided = true;
  bool emissive() const { return emission.x > 0 || emission.y > 0 || emission.z > 0; }
  bool lambertian() const { return metallic == 0 && specular == 0; }
  // Whether some ray hits on it are not there: cut-outs, and back faces of a single-sided one.
  bool filters_hits() const { return masked || !double_sided; }
};

// Where normalised shutter time `time` falls among `count` >= 2 motion steps spread evenly
// over the shutter: between step k and k + 1, a fraction f of the way.
struct MotionStep {
  size_t k;
  float f;
};
inline MotionStep motion_step(size_t count, float time) {
  const float x = time * float(count - 1);
  const size_t k = std::min(size_t(x), count - 2);
  return {k, x - float(k)};
}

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
  // Where the material has a normal map: per vertex, the directions of increasing u and v of
  // its texture coordinates (at shutter open), unnormalised: the tangent frame's axes.
  std::vector<glm::vec3> tangents, bitangents;
  // COLOR_0, linear RGBA per vertex: multiplies the base colour and its alpha. Empty: white.
  std::vector<glm::vec4> colours;

  bool moving() const { return !steps.empty(); }
  glm::vec3 vertex(uint32_t i, float time) const {
    return steps.empty() ? positions[i] : at_time(steps, i, time);
  }
  glm::vec3 normal(uint32_t i, float time) const {
    return normal_steps.empty() ? normals[i] : at_time(normal_steps, i, time);
  }

 private:
  static glm::vec3 at_time(const std::vector<std::vector<glm::vec3>>& steps, uint32_t i, float time) {
    const auto [k, f] = motion_step(steps.size(), time);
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
    const auto [k, f] = motion_step(steps.size(), time);
    glm::mat4 m = (1 - f) * steps[k] + f * steps[k + 1];
    glm::vec3 ex = glm::normalize(glm::vec3(m[0]));
    glm::vec3 ey = glm::normalize(glm::vec3(m[1]) - glm::dot(glm::vec3(m[1]), ex) * ex);
    return glm::mat4(glm::vec4(ex, 0), glm::vec4(ey, 0), glm::vec4(glm::cross(ex, ey), 0), m[3]);
  }
};

// A KHR_lights_punctual light, placed by its node: at `positions`, shining along
// `directions` (the node's -z), one entry each when it does not move, else one per motion
// step as for meshes.
struct PunctualLight {
  enum class Type { point, spot, directional };
  Type type = Type::point;
  std::string name;
  // Colour times intensity, taken as radiometric: W/sr for point and spot lights (the
  // extension's candela), W/m^2 for directional ones (its lux).
  glm::vec3 intensity{1.0f};
  float range = 0;                     // 0: unlimited
  float cos_inner = 1, cos_outer = 0;  // of the spot's cone angles
  std::vector<glm::vec3> positions, directions;

  glm::vec3 position(float time) const { return at_time(positions, time); }
  glm::vec3 direction(float time) const { return glm::normalize(at_time(directions, time)); }

 private:
  static glm::vec3 at_time(const std::vector<glm::vec3>& steps, float time) {
    if (steps.size() == 1) return steps[0];
    const auto [k, f] = motion_step(steps.size(), time);
    return (1 - f) * steps[k] + f * steps[k + 1];
  }
};

struct Scene {
  std::string source;        // the file it came from, for messages and metadata
  std::string content_hash;  // of its files' bytes (render/gltf_file.h)
  float shutter_open = 0, shutter_close = 0;  // animation time, seconds
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<PunctualLight> punctual_lights;
  std::optional<Environment> environment;  // none: nothing arrives from far away
  Camera camera;
  glm::vec3 bounds_min{0.0f}, bounds_max{0.0f};

  bool moving() const {
    for (const Mesh& m : meshes)
      if (m.moving()) return true;
    for (const PunctualLight& l : punctual_lights)
      if (l.positions.size() > 1) return true;
    return !camera.steps.empty();
  }
  // Whether every surface is Lambertian (materials no mesh uses, such as the loader's
  // default material, do not count).
  bool lambertian() const {
    return std::all_of(meshes.begin(), meshes.end(), [&](const Mesh& m) { return materials[m.material].lambertian(); });
  }
  // Whether anything emits: an emissive material, a punctual light or an environment.
  bool lit() const {
    for (const Mesh& m : meshes)
      if (materials[m.material].emissive()) return true;
    return !punctual_lights.empty() || environment.has_value();
  }
};

// A texture slot's coordinates at barycentrics (u, v) of a triangle.
inline glm::vec2 texture_coordinates(const Mesh& mesh, glm::uvec3 tri, float u, float v, const TextureSlot& slot) {
  const auto& uv = mesh.uvs[slot.uv_set];
  const glm::vec2 st = (1 - u - v) * uv[tri.x] + u * uv[tri.y] + v * uv[tri.z];
  return slot.transformed ? glm::vec2(slot.transform * glm::vec3(st, 1.0f)) : st;
}

// A material colour (factor times texture) at barycentrics (u, v) of a triangle.
inline glm::vec3 surface_colour(const Scene& scene, const Mesh& mesh, glm::uvec3 tri, float u, float v,
                                glm::vec3 factor, TextureSlot slot) {
  if (slot.texture < 0) return factor;
  return factor * scene.textures[slot.texture].lookup(texture_coordinates(mesh, tri, u, v, slot));
}

// The vertex colour at barycentrics (u, v) of a triangle: white where the mesh has none.
inline glm::vec4 vertex_colour(const Mesh& mesh, glm::uvec3 tri, float u, float v) {
  if (mesh.colours.empty()) return glm::vec4(1.0f);
  return (1 - u - v) * mesh.colours[tri.x] + u * mesh.colours[tri.y] + v * mesh.colours[tri.z];
}

// The base colour: factor times texture times vertex colour.
inline glm::vec3 base_colour(const Scene& scene, const Mesh& mesh, glm::uvec3 tri, float u, float v) {
  const Material& material = scene.materials[mesh.material];
  const glm::vec3 colour = surface_colour(scene, mesh, tri, u, v, material.albedo, material.albedo_texture);
  return mesh.colours.empty() ? colour : colour * glm::vec3(vertex_colour(mesh, tri, u, v));
}

// Whether a masked material's surface is there at barycentrics (u, v) of a triangle: its
// base colour alpha (factor, texture and vertex colour) reaches the cutoff.
inline bool surface_present(const Scene& scene, const Mesh& mesh, glm::uvec3 tri, float u, float v) {
  const Material& material = scene.materials[mesh.material];
  if (!material.masked) return true;
  float alpha = material.alpha * vertex_colour(mesh, tri, u, v).w;
  if (const TextureSlot& slot = material.albedo_texture; slot.texture >= 0)
    alpha *= scene.textures[slot.texture].alpha_lookup(texture_coordinates(mesh, tri, u, v, slot));
  return alpha >= material.alpha_cutoff;
}

}  // namespace pmj
