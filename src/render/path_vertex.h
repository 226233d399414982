// Where a path meets a surface, and the rays it leaves by: the geometry every path tracer
// here (the integrator and the benchmarks' bare tracers) computes the same way.
#pragma once

#include <span>

#include <glm/glm.hpp>

#include "render/ray_tracer.h"
#include "render/scene.h"

namespace pmj {

struct PathVertex {
  glm::uvec3 triangle;  // its vertex indices
  glm::vec3 p;          // the hit point, interpolated on the triangle
  glm::vec3 ng;         // unit geometric normal, on the front side by winding
  glm::vec3 facing;     // ng turned toward the incoming ray: both faces reflect
  float cos_out;        // of the incoming ray with ng: > 0 on the front, where emitters emit
  float magnitude;      // the triangle's vertex_magnitude, for offsetting rays
};

// The vertex where a ray of unit `direction` met `hit` on `mesh` at shutter time `time`;
// `faces` are the mesh's (RayTracer::faces), or empty where it moves.
inline PathVertex path_vertex(const Mesh& mesh, std::span<const Face> faces, const Hit& hit, glm::vec3 direction,
                              float time) {
  const glm::uvec3 tri = mesh.triangles[hit.triangle];
  const glm::vec3 p0 = mesh.vertex(tri.x, time), p1 = mesh.vertex(tri.y, time), p2 = mesh.vertex(tri.z, time);
  const Face face = faces.empty() ? face_of(p0, p1, p2) : faces[hit.triangle];
  const float cos_out = -glm::dot(face.normal, direction);
  const glm::vec3 p = (1 - hit.u - hit.v) * p0 + hit.u * p1 + hit.v * p2;
  return {tri, p, face.normal, cos_out > 0 ? face.normal : -face.normal, cos_out, face.magnitude};
}

// The origin of a ray leaving the vertex in direction wi.
inline glm::vec3 leaving(const PathVertex& v, glm::vec3 wi) { return offset_ray_origin(v.p, v.ng, wi, v.magnitude); }

struct ShadowRay {
  glm::vec3 origin, direction;
  float t_max;
};

// From the vertex toward `target` (a point on a light, in direction wi from it): from the
// offset origin, stopping short of the light's own surface.
inline ShadowRay shadow_ray(const PathVertex& v, glm::vec3 wi, glm::vec3 target) {
  const glm::vec3 origin = leaving(v, wi);
  const glm::vec3 shadow = target - origin;
  const float length = glm::length(shadow);
  return {origin, shadow / length, length * (1.0f - shadow_ray_shortening)};
}

}  // namespace pmj
