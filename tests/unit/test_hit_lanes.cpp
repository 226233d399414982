// The vertices, shading normals and base colours the vector kernel of render/hit_lanes.cpp
// computes for a batch of hits are, bit for bit and on every instruction set this CPU runs,
// what path_vertex, shading_normal and base_colour give one hit at a time (the base colour
// factor alone where vertex colours multiply it); the hits it cannot take (a moving mesh) and
// the misses it leaves to them.
#include <gtest/gtest.h>

#include <string>

#include "render/hit_lanes.h"
#include "render/path_vertex.h"
#include "render/shading_normal.h"
#include "samplers/batched_draws.h"
#include "support/lane_checks.h"
#include "samplers/bits.h"
#include "samplers/hash.h"

namespace pmj {
namespace {

using test::expect_bits, test::in_cube, test::uniform;


// A grid of `cells` x `cells` quads about `centre`, its vertices jittered, so that the
// triangles are tilted every way and every coordinate sums rounded terms; with jittered
// vertex normals if `smooth`.
Mesh jittered_grid(SplitMix64& rng, glm::vec3 centre, int cells, bool smooth, uint32_t material) {
  Mesh mesh;
  mesh.material = material;
  for (int i = 0; i <= cells; ++i)
    for (int j = 0; j <= cells; ++j) {
      mesh.positions.push_back(centre + glm::vec3(float(i) / cells - 0.5f, 0.0f, float(j) / cells - 0.5f) +
                               in_cube(rng, 0.3f / cells));
      if (smooth) mesh.normals.push_back(glm::normalize(glm::vec3(0.0f, 1.0f, 0.0f) + in_cube(rng, 0.8f)));
    }
  auto at = [&](int i, int j) { return uint32_t(i * (cells + 1) + j); };
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      mesh.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  return mesh;
}

// `extra` more small grids beside the four below, so that the kernel's per-mesh tables exceed
// a vector's lanes (it gathers from them) or not (it holds them in a vector).
Scene grids(int extra = 0) {
  SplitMix64 rng(11);
  Scene scene;
  Material red, blue;
  red.albedo = glm::vec3(0.7f, 0.1f, 0.05f), blue.albedo = glm::vec3(0.1f, 0.2f, 0.6f);
  scene.materials = {red, blue};
  // Smooth and flat and vertex-coloured, the kernel's; a moving one, the scalar code's.
  scene.meshes.push_back(jittered_grid(rng, {-0.6f, 0.0f, -0.6f}, 6, true, 0));
  scene.meshes.push_back(jittered_grid(rng, {0.6f, 0.1f, -0.6f}, 5, false, 1));
  Mesh moving = jittered_grid(rng, {-0.6f, -0.1f, 0.6f}, 4, true, 0);
  moving.steps = {moving.positions, moving.positions};
  for (glm::vec3& p : moving.steps[1]) p.y += 0.05f;
  moving.normal_steps = {moving.normals, moving.normals};
  scene.meshes.push_back(moving);
  Mesh coloured = jittered_grid(rng, {0.6f, 0.0f, 0.6f}, 4, false, 1);
  coloured.colours.assign(coloured.positions.size(), glm::vec4(0.5f, 0.9f, 0.3f, 1.0f));
  scene.meshes.push_back(coloured);
  for (int i = 0; i < extra; ++i)
    scene.meshes.push_back(jittered_grid(rng, glm::vec3(-1.2f + 0.15f * float(i), 0.2f, 0.0f), 1, i % 2 == 0, i % 2));
  scene.bounds_min = glm::vec3(-1.5f), scene.bounds_max = glm::vec3(1.5f);
  return scene;
}

TEST(HitLanes, MatchTheScalarVertexNormalAndColourOnEveryInstructionSet) {
  const std::vector<int64_t> targets = batched::targets();
  ASSERT_GE(targets.size(), 2u);  // a vector target and the one-lane fallback at least
  for (const int extra : {0, 20}) {
  const Scene scene = grids(extra);
  const RayTracer tracer(scene);
  for (int64_t target : targets) {
    batched::use_target(target);
    SplitMix64 rng(uint64_t(target) * 3 + 1);
    const size_t n = 1001;  // not a multiple of any vector width
    std::vector<Ray> rays(n);
    for (Ray& ray : rays) {  // from above and below, some missing every grid
      const glm::vec3 target_point = in_cube(rng, 2.6f) * glm::vec3(1.0f, 0.1f, 1.0f);
      ray.origin = glm::vec3(0.0f, rng.below(2) ? 3.0f : -3.0f, 0.0f) + in_cube(rng, 2.0f);
      ray.direction = glm::normalize(target_point - ray.origin);
      ray.t_max = std::numeric_limits<float>::infinity(), ray.time = uniform(rng);
    }
    std::vector<Hit> hits(n);
    tracer.intersect(rays, hits);
    HitLanes lanes;
    hit_vertices(tracer.surfaces(), hits, rays, lanes);
    size_t in_kernel = 0, scalar_hits = 0;
    for (size_t k = 0; k < n; ++k) {
      const std::string what = std::string(batched::target_name(target)) + ", hit " + std::to_string(k);
      const Hit& hit = hits[k];
      if (!hit.found()) {
        EXPECT_TRUE(lanes.scalar[k]) << what;
        continue;
      }
      const Mesh& mesh = scene.meshes[hit.mesh];
      const bool takes = !mesh.moving();
      ASSERT_EQ(!lanes.scalar[k], takes) << what;
      if (!takes) {
        ++scalar_hits;
        continue;
      }
      ++in_kernel;
      const PathVertex v = path_vertex(mesh, tracer.faces(hit.mesh), hit, rays[k].direction, rays[k].time);
      expect_bits(lanes.p[k], v.p, what);
      expect_bits(lanes.ng[k], v.ng, what);
      expect_bits(lanes.facing[k], v.facing, what);
      EXPECT_EQ(lanes.cos_out[k], v.cos_out) << what;
      EXPECT_EQ(lanes.magnitude[k], v.magnitude) << what;
      const Material& material = scene.materials[mesh.material];
      expect_bits(lanes.shading_normal[k],
                  shading_normal(scene, mesh, material, v.triangle, hit.u, hit.v, rays[k].time, v.ng, v.facing), what);
      if (mesh.colours.empty()) expect_bits(lanes.albedo[k], base_colour(scene, mesh, v.triangle, hit.u, hit.v), what);
      expect_bits(lanes.albedo[k], material.albedo, what);
    }
    // Both the kernel's hits and the scalar code's occur, or the comparison proves little.
    EXPECT_GT(in_kernel, n / 4) << in_kernel;
    EXPECT_GT(scalar_hits, n / 20) << scalar_hits;
  }
  }
  batched::use_target(0);
}

}  // namespace
}  // namespace pmj
