// The normal a surface is shaded with: the interpolated vertex normal (or the face's), bent
// by the material's normal map in the tangent frame of its texture coordinates.
#pragma once

#include <glm/glm.hpp>

#include "render/scene.h"

namespace pmj {

// The normal n bent by the material's normal map at barycentrics (u, v) of triangle `tri`.
inline glm::vec3 mapped_normal(const Scene& scene, const Mesh& mesh, const Material& material, glm::uvec3 tri, float u,
                               float v, glm::vec3 n) {
  const glm::vec3 texel = surface_colour(scene, mesh, tri, u, v, glm::vec3(1.0f), material.normal_texture);
  const glm::vec3 bend = (2.0f * texel - 1.0f) * glm::vec3(material.normal_scale, material.normal_scale, 1.0f);
  auto at = [&](const std::vector<glm::vec3>& a) { return (1 - u - v) * a[tri.x] + u * a[tri.y] + v * a[tri.z]; };
  glm::vec3 t = at(mesh.tangents);
  t -= glm::dot(n, t) * n;
  if (!(glm::dot(t, t) > 0)) return n;
  t = glm::normalize(t);
  // The bitangent completes the frame on the side the texture's v increases toward.
  const glm::vec3 b = glm::dot(glm::cross(n, t), at(mesh.bitangents)) < 0 ? -glm::cross(n, t) : glm::cross(n, t);
  const glm::vec3 bent = bend.x * t + bend.y * b + bend.z * n;
  return glm::dot(bent, bent) > 0 ? glm::normalize(bent) : n;
}

// At barycentrics (u, v) of triangle `tri` at shutter time `time`, on the side of `facing`
// (the geometric normal turned toward the incoming ray); `ng` is the front face's normal. The
// map is applied to the front side's normal, then the result turned with it, so that both
// faces of a double-sided surface show the same relief.
inline glm::vec3 shading_normal(const Scene& scene, const Mesh& mesh, const Material& material, glm::uvec3 tri,
                                float u, float v, float time, glm::vec3 ng, glm::vec3 facing) {
  glm::vec3 n = ng;
  if (!mesh.normals.empty()) {
    const glm::vec3 m =
        (1 - u - v) * mesh.normal(tri.x, time) + u * mesh.normal(tri.y, time) + v * mesh.normal(tri.z, time);
    if (glm::dot(m, m) > 0) n = glm::normalize(m);
  }
  if (material.normal_texture.texture >= 0 && !mesh.tangents.empty()) n = mapped_normal(scene, mesh, material, tri, u, v, n);
  return glm::dot(n, facing) < 0 ? -n : n;
}

}  // namespace pmj
