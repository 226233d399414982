// Where a batch of rays met the scene, a vector of hits at a time: the vertex (path_vertex.h)
// and the shading normal (shading_normal.h) of hits on meshes that neither move nor carry a
// normal map, which is most of them in most scenes, and their material's base colour factor
// (their base colour where they have no texture or vertex colours for it). Written with
// Google Highway and dispatched at run time as the scatter kernel is (render/scatter.h);
// every lane computes, operation for operation, what the scalar functions give, and marks
// the hits it leaves to them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "render/ray_tracer.h"

namespace pmj {

// The scene's meshes as flat tables the kernel gathers from, built with the tracer.
struct SurfaceTable {
  // Per mesh: where its triangles start in the per-triangle tables; whether the kernel takes
  // its hits (-1: static, no normal map) or not (0); whether it has vertex normals (-1); its
  // material's base colour factor (3 floats).
  std::vector<int32_t> triangle_base, taken, smooth;
  std::vector<float> albedo;
  // Per triangle, every mesh's in turn: its corners' indices into the per-vertex tables (3),
  // and its face (4 floats: unit normal and vertex magnitude), at shutter open.
  std::vector<int32_t> corners;
  std::vector<Face> faces;
  // Per vertex: position and normal (0 where the mesh has none), 3 floats each.
  std::vector<float> positions, normals;

  explicit SurfaceTable(const Scene& scene);
};

// The kernel's results, one entry per hit of the batch.
struct HitLanes {
  std::vector<glm::vec3> p, ng, facing, shading_normal, albedo;  // albedo: the factor alone
  std::vector<float> cos_out, magnitude;  // as PathVertex has them
  std::vector<int32_t> scalar;            // -1: a hit the scalar functions are to compute
};

// For hits[k] of rays[k], k < hits.size(): the vertex, shading normal and base colour factor
// into lanes, or lanes.scalar[k] set where the hit is not the kernel's (or found nothing).
void hit_vertices(const SurfaceTable& table, std::span<const Hit> hits, std::span<const Ray> rays, HitLanes& lanes);

}  // namespace pmj
