// Batches of rays, traced in Embree's packets, find exactly what single rays find, whatever
// rays share their packets: what lets the wavefront integrator give a sample the same value
// in any batch.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "render/ray_tracer.h"
#include "samplers/hash.h"

namespace pmj {
namespace {

double uniform(SplitMix64& rng) { return double(rng.next() >> 11) * 0x1p-53; }

glm::vec3 in_cube(SplitMix64& rng, double side) {
  return glm::vec3(float(side * (uniform(rng) - 0.5)), float(side * (uniform(rng) - 0.5)),
                   float(side * (uniform(rng) - 0.5)));
}

// Triangles with vertices uniform in a cube of side 2, as two meshes.
Scene random_triangles(SplitMix64& rng) {
  Scene scene;
  scene.materials.resize(1);
  for (int m = 0; m < 2; ++m) {
    Mesh mesh;
    for (uint32_t v = 0; v < 3 * 150; v += 3) {
      for (int k = 0; k < 3; ++k) mesh.positions.push_back(in_cube(rng, 2.0));
      mesh.triangles.emplace_back(v, v + 1, v + 2);
    }
    scene.meshes.push_back(std::move(mesh));
  }
  return scene;
}

// Rays from inside and around the cube in every direction, some ending short; and a few
// that Embree must not be given: NaN and huge origins, NaN extents.
std::vector<Ray> random_rays(SplitMix64& rng, size_t count) {
  std::vector<Ray> rays;
  for (size_t k = 0; k < count; ++k) {
    glm::vec3 d = in_cube(rng, 2.0);
    if (glm::dot(d, d) == 0) d = {0, 0, 1};
    const float t_max = k % 3 == 0 ? float(3 * uniform(rng)) : std::numeric_limits<float>::infinity();
    rays.push_back({in_cube(rng, 4.0), glm::normalize(d), t_max, 0.0f});
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  rays[7].origin.x = nan;
  rays[20].origin.y = 1e30f;
  rays[33].t_max = nan;
  return rays;
}

void expect_same(const Hit& a, const Hit& b, size_t k) {
  ASSERT_EQ(a.found(), b.found()) << "ray " << k;
  if (!a.found()) return;
  EXPECT_EQ(a.mesh, b.mesh) << "ray " << k;
  EXPECT_EQ(a.triangle, b.triangle) << "ray " << k;
  EXPECT_EQ(a.t, b.t) << "ray " << k;
  EXPECT_EQ(a.u, b.u) << "ray " << k;
  EXPECT_EQ(a.v, b.v) << "ray " << k;
}

class RayBatches : public testing::TestWithParam<Intersection> {};

TEST_P(RayBatches, ClosestHitsAreThoseOfSingleRays) {
  SplitMix64 rng(11);
  const Scene scene = random_triangles(rng);
  const RayTracer tracer(scene, GetParam());
  const std::vector<Ray> rays = random_rays(rng, 3001);
  std::vector<Hit> hits(rays.size());
  tracer.intersect(rays, hits);
  size_t found = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    Hit single{};
    single.mesh = Hit::no_hit;
    if (!tracer.intersect(rays[k].origin, rays[k].direction, single, rays[k].t_max)) single.mesh = Hit::no_hit;
    expect_same(hits[k], single, k);
    found += hits[k].found();
  }
  // Both outcomes are exercised.
  EXPECT_GT(found, rays.size() / 10);
  EXPECT_LT(found, rays.size());
  EXPECT_FALSE(hits[7].found());
  EXPECT_FALSE(hits[20].found());
  EXPECT_FALSE(hits[33].found());
}

TEST_P(RayBatches, OcclusionIsThatOfSingleRays) {
  SplitMix64 rng(12);
  const Scene scene = random_triangles(rng);
  const RayTracer tracer(scene, GetParam());
  const std::vector<Ray> rays = random_rays(rng, 3001);
  std::vector<uint8_t> blocked(rays.size());
  tracer.occluded(rays, blocked);
  size_t count = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    EXPECT_EQ(bool(blocked[k]), tracer.occluded(rays[k].origin, rays[k].direction, rays[k].t_max)) << "ray " << k;
    count += blocked[k];
  }
  EXPECT_GT(count, rays.size() / 10);
  EXPECT_LT(count, rays.size());
  // Untraceable rays count as blocked, as single ones do.
  EXPECT_TRUE(blocked[7] && blocked[20] && blocked[33]);
}

// The same rays in other packets (shifted by one, three and five lanes, and one at a time)
// get the same results bit for bit.
TEST_P(RayBatches, ALanesResultDoesNotDependOnItsPacket) {
  SplitMix64 rng(13);
  const Scene scene = random_triangles(rng);
  const RayTracer tracer(scene, GetParam());
  const std::vector<Ray> rays = random_rays(rng, 1000);
  std::vector<Hit> hits(rays.size());
  std::vector<uint8_t> blocked(rays.size());
  tracer.intersect(rays, hits);
  tracer.occluded(rays, blocked);
  for (size_t shift : {1, 3, 5}) {
    const std::span<const Ray> shifted(rays.begin() + long(shift), rays.end());
    std::vector<Hit> other(shifted.size());
    std::vector<uint8_t> other_blocked(shifted.size());
    tracer.intersect(shifted, other);
    tracer.occluded(shifted, other_blocked);
    for (size_t k = 0; k < shifted.size(); ++k) {
      expect_same(other[k], hits[k + shift], k + shift);
      EXPECT_EQ(other_blocked[k], blocked[k + shift]) << "ray " << k + shift;
    }
  }
  for (size_t k = 0; k < rays.size(); k += 37) {
    Hit alone[1];
    tracer.intersect(std::span(&rays[k], 1), alone);
    expect_same(alone[0], hits[k], k);
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, RayBatches, testing::ValuesIn(all_intersections),
                         [](const auto& info) { return std::string(intersection_name(info.param)); });

}  // namespace
}  // namespace pmj
