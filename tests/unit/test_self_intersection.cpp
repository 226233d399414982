// Rays leaving a surface through offset_ray_origin do not hit the triangle they leave, at
// scales and distances from the world origin where the rounding of hit points differs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>

#include "render/ray_tracer.h"
#include "samplers/hash.h"

namespace pmj {
namespace {

// Uniform in [0, 1), from the top 53 bits.
double uniform(SplitMix64& rng) { return double(rng.next() >> 11) * 0x1p-53; }

// Uniform on the unit sphere: z uniform on [-1, 1] (Archimedes), the azimuth uniform.
glm::dvec3 on_unit_sphere(SplitMix64& rng) {
  double z = 2 * uniform(rng) - 1, phi = 2 * std::numbers::pi * uniform(rng), r = std::sqrt(1 - z * z);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// `count` triangles with vertices uniform in a cube of side `scale` centred on `centre`: at
// centre 0 the coordinates straddle zero, so a hit point can be much smaller than the
// vertices it is interpolated from.
Scene random_triangles(SplitMix64& rng, uint32_t count, double scale, glm::dvec3 centre) {
  Scene scene;
  scene.materials.resize(1);  // the default Lambertian; the tracer needs no lights
  Mesh mesh;
  mesh.name = "triangles";
  for (uint32_t v = 0; v < 3 * count; v += 3) {
    for (int k = 0; k < 3; ++k) {
      glm::dvec3 u(uniform(rng), uniform(rng), uniform(rng));
      mesh.positions.emplace_back(centre + scale * (u - 0.5));
    }
    mesh.triangles.emplace_back(v, v + 1, v + 2);
  }
  scene.meshes.push_back(std::move(mesh));
  return scene;
}

struct Counts {
  int primary = 0, hits = 0, spawned = 0, hit_others = 0, self_hits = 0;
  void add(const Counts& c) {
    primary += c.primary, hits += c.hits, spawned += c.spawned;
    hit_others += c.hit_others, self_hits += c.self_hits;
  }
  void print(const std::string& what) const {
    std::printf("%s: %d of %d rays hit; of the %d spawned there, %d hit another triangle, %d their own\n",
                what.c_str(), hits, primary, spawned, hit_others, self_hits);
  }
};

// Rays aimed at points of every triangle (uniform on it, or within `near` of the world
// origin when near > 0); from each hit (on whichever triangle the ray meets first), rays in
// random directions, leaving as the integrator's do.
Counts spawn_from_hits(const Scene& scene, SplitMix64& rng, int rays_per_triangle, int spawned_per_hit,
                       double near = 0, Intersection intersection = default_intersection) {
  RayTracer tracer(scene, intersection);
  const Mesh& mesh = scene.meshes[0];
  Counts counts;
  for (glm::uvec3 tri : mesh.triangles) {
    glm::dvec3 p0 = mesh.positions[tri.x], p1 = mesh.positions[tri.y], p2 = mesh.positions[tri.z];
    glm::dvec3 normal = glm::cross(p1 - p0, p2 - p0);
    double size = std::sqrt(glm::length(normal));  // sqrt(2 area): the triangle's linear size
    if (!(size > 0)) continue;  // vertices rounded onto a line: nothing to aim at
    normal = glm::normalize(normal);
    for (int r = 0; r < rays_per_triangle; ++r) {
      // A point of the triangle (the unit square folded onto it), seen from about the
      // triangle's size away, off alternate faces and to a random side.
      double b1 = uniform(rng), b2 = uniform(rng);
      if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
      glm::dvec3 target = p0 + b1 * (p1 - p0) + b2 * (p2 - p0);
      if (near > 0) {  // the point of the triangle's plane nearest a random point by the origin
        glm::dvec3 q = near * uniform(rng) * on_unit_sphere(rng);
        target = q - glm::dot(q - p0, normal) * normal;
      }
      glm::dvec3 from = target + size * ((r % 2 ? 1.0 : -1.0) * normal + 0.5 * on_unit_sphere(rng));
      ++counts.primary;
      Hit hit;
      if (!tracer.intersect(glm::vec3(from), glm::vec3(glm::normalize(target - from)), hit)) continue;
      ++counts.hits;
      // The hit point and the geometric normal exactly as trace_path computes them.
      glm::uvec3 t = mesh.triangles[hit.triangle];
      glm::vec3 q0 = mesh.positions[t.x], q1 = mesh.positions[t.y], q2 = mesh.positions[t.z];
      glm::vec3 p = (1 - hit.u - hit.v) * q0 + hit.u * q1 + hit.v * q2;
      glm::vec3 ng = glm::normalize(glm::cross(q1 - q0, q2 - q0));
      // Directions over the whole sphere: offset_ray_origin moves to whichever face d leaves.
      for (int s = 0; s < spawned_per_hit; ++s) {
        glm::vec3 d(on_unit_sphere(rng));
        ++counts.spawned;
        Hit next;
        if (!tracer.intersect(offset_ray_origin(p, ng, d, vertex_magnitude(q0, q1, q2)), d, next)) continue;
        if (next.mesh == hit.mesh && next.triangle == hit.triangle)
          ++counts.self_hits;
        else
          ++counts.hit_others;
      }
    }
  }
  return counts;
}

class SpawnedRays : public testing::TestWithParam<Intersection> {};

TEST_P(SpawnedRays, NeverHitTheirOwnTriangle) {
  SplitMix64 rng(2024);
  Counts total;
  for (double scale : {1e-3, 1e-1, 1.0, 1e2, 1e4})
    for (double distance : {0.0, 1e2, 1e4}) {
      Scene scene = random_triangles(rng, 200, scale, distance * on_unit_sphere(rng));
      Counts c = spawn_from_hits(scene, rng, 4, 20, 0, GetParam());
      std::ostringstream stream;
      stream << "scale " << scale << ", distance " << distance;
      const std::string what = stream.str();
      c.print(what);
      EXPECT_EQ(c.self_hits, 0) << what;
      // Triangles an ulp or so across at 1e4 can round to slivers the aim misses; the rest
      // must be hit, or there is little to test. Embree's fast test misses more of those
      // slivers (a fifth of the rays at scale 1e-3, distance 1e4), the watertight one few.
      if (GetParam() == Intersection::watertight) {
        EXPECT_GT(c.hits, c.primary * 9 / 10) << what;
      }
      total.add(c);
    }
  total.print("total");
}

INSTANTIATE_TEST_SUITE_P(Modes, SpawnedRays, testing::ValuesIn(all_intersections),
                         [](const auto& info) { return std::string(intersection_name(info.param)); });

// Large triangles through the origin, hit near it: the hit point is tiny, but its rounding
// error (and Embree's) is of the size of the vertices. An offset scaled by the hit point
// alone re-hit the triangle in 29% of the rays at S = 1e4 and 16% at S = 10 (hits within
// S / 1000 of the origin).
Scene triangles_through_origin(SplitMix64& rng, uint32_t count, double size) {
  Scene scene;
  scene.materials.resize(1);
  Mesh mesh;
  for (uint32_t v = 0; v < 3 * count; v += 3) {
    glm::dvec3 n = on_unit_sphere(rng);
    glm::dvec3 s = glm::normalize(glm::cross(n, std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    glm::dvec3 t = glm::cross(n, s);
    double a = 2 * std::numbers::pi * uniform(rng);
    for (int k = 0; k < 3; ++k) {  // corners 120 degrees apart: the origin is inside
      double angle = a + 2 * std::numbers::pi * k / 3;
      mesh.positions.emplace_back(size * (std::cos(angle) * s + std::sin(angle) * t));
    }
    mesh.triangles.emplace_back(v, v + 1, v + 2);
  }
  scene.meshes.push_back(std::move(mesh));
  return scene;
}

TEST(OffsetRayOrigin, LargeTrianglesHitNearTheOrigin) {
  SplitMix64 rng(77);
  for (double size : {10.0, 1e2, 1e4}) {
    Counts c = spawn_from_hits(triangles_through_origin(rng, 50, size), rng, 8, 20, size * 1e-3);
    c.print("size " + std::to_string(size));
    EXPECT_EQ(c.self_hits, 0) << size;
    EXPECT_GT(c.hits, c.primary * 9 / 10) << size;
  }
}

}  // namespace
}  // namespace pmj
