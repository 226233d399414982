// Light samples made for a batch of vertices (Lights::sample of lanes, most of it in the
// vector kernel of render/light_lanes.cpp) are, bit for bit and on every instruction set
// this CPU runs, the samples Lights::sample makes one vertex at a time: on area lights seen
// from near (sampled by solid angle, which the kernel leaves to the scalar code) and far
// (by area, in the kernel), from behind, on a moving emitter and a masked one (the scalar
// code's), and on a point light chosen among them.
#include <gtest/gtest.h>

#include <string>

#include "render/lights.h"
#include "samplers/batched_draws.h"
#include "support/lane_checks.h"
#include "samplers/bits.h"
#include "samplers/hash.h"

namespace pmj {
namespace {

using test::expect_bits, test::uniform;


Mesh quad(glm::vec3 corner, glm::vec3 a, glm::vec3 b, uint32_t material) {
  Mesh mesh;
  mesh.positions = {corner, corner + a, corner + a + b, corner + b};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh.material = material;
  return mesh;
}

Scene lit_scene() {
  Scene scene;
  Material grey, white, coloured, masked;
  grey.albedo = glm::vec3(0.5f);
  white.emission = glm::vec3(15.0f);
  coloured.emission = glm::vec3(1.0f, 2.0f, 3.0f);
  masked.emission = glm::vec3(4.0f), masked.masked = true, masked.alpha = 0.75f, masked.alpha_cutoff = 0.5f;
  scene.materials = {grey, white, coloured, masked};
  // A small ceiling light facing down, a large wall light, a moving one and a masked one;
  // tilted, so that every coordinate of a point on them sums rounded terms, and of triangles
  // of unequal areas, so that their densities differ.
  scene.meshes.push_back(quad({-0.25f, 1.9f, -0.25f}, {0.01f, 0.02f, 0.5f}, {0.5f, 0.03f, -0.07f}, 1));
  scene.meshes.push_back(quad({-1.0f, 0.0f, -1.0f}, {0.1f, 2.0f, 0.3f}, {2.0f, -0.1f, 0.2f}, 2));
  scene.meshes.back().positions[3] += glm::vec3(0.3f, 0.4f, -0.1f);
  Mesh moving = quad({0.9f, 0.5f, -0.5f}, {0.0f, 0.3f, 0.0f}, {0.0f, 0.0f, 0.3f}, 1);
  moving.steps = {moving.positions, moving.positions};
  for (glm::vec3& p : moving.steps[1]) p.y += 0.2f;
  scene.meshes.push_back(moving);
  scene.meshes.push_back(quad({-0.9f, 0.5f, 0.5f}, {0.0f, 0.0f, -0.3f}, {0.0f, 0.3f, 0.0f}, 3));
  PunctualLight point;
  point.type = PunctualLight::Type::point, point.intensity = glm::vec3(2.0f);
  point.positions = {glm::vec3(0.3f, 1.5f, 0.2f)}, point.directions = {glm::vec3(0.0f, -1.0f, 0.0f)};
  scene.punctual_lights = {point};
  scene.bounds_min = glm::vec3(-1.0f, 0.0f, -1.0f), scene.bounds_max = glm::vec3(1.0f, 2.0f, 1.0f);
  return scene;
}

// The kernel holds a table with no more rows than lanes in a vector, and gathers from a
// larger one: the scene of eight emitters and five sources, and its ceiling light alone (two
// emitters, two sources), give both on every vector target.
Scene ceiling_light_scene() {
  Scene scene = lit_scene();
  scene.meshes.resize(1);
  return scene;
}

TEST(LightLanes, MatchTheScalarSamplesOnEveryInstructionSet) {
  const std::vector<int64_t> targets = batched::targets();
  ASSERT_GE(targets.size(), 2u);  // a vector target and the one-lane fallback at least
  for (const Scene& scene : {lit_scene(), ceiling_light_scene()}) {
  const Lights lights(scene);
  for (int64_t target : targets) {
    batched::use_target(target);
    SplitMix64 rng(uint64_t(target) * 5 + 3);
    const size_t n = 1001;  // not a multiple of any vector width
    ScatterLanes l;
    l.make_room(n);
    std::vector<Point2> points(n);
    for (size_t k = 0; k < n; ++k) {
      // Inside the box and beyond it, near the lights and far off, some points exactly on a
      // light's plane; every choice and point of the unit square, its edges included.
      const float scale = rng.below(4) == 0 ? 20.0f : 2.2f;
      l.p[k] = glm::vec3(scale * (uniform(rng) - 0.5f), scale * uniform(rng) - 0.1f, scale * (uniform(rng) - 0.5f));
      if (rng.below(16) == 0) l.p[k].y = 1.999f;
      l.time[k] = uniform(rng);
      l.choices[k] = {uniform(rng), uniform(rng)};
      points[k] = rng.below(16) == 0 ? Point2{0.0f, float(rng.below(2)) * 0x1.fffffep-1f}
                                     : Point2{uniform(rng), uniform(rng)};
      l.light_point[k] = points[k];
    }
    lights.sample(l, n);
    size_t in_kernel = 0, unlit = 0;
    for (size_t k = 0; k < n; ++k) {
      const std::string what = std::string(batched::target_name(target)) + ", vertex " + std::to_string(k);
      const LightSample e = lights.sample(l.choices[k].x, points[k], l.p[k], l.time[k]);
      expect_bits(l.light_wi[k], e.wi, what);
      expect_bits(l.light_position[k], e.position, what);
      expect_bits(l.light_radiance[k], e.radiance, what);
      EXPECT_EQ(l.light_pdf[k], e.pdf) << what;
      EXPECT_EQ(bool(l.light_delta[k]), e.delta) << what;
      EXPECT_EQ(bool(l.light_infinite[k]), e.infinite) << what;
      in_kernel += l.light_scalar[k] == 0;
      unlit += l.light_scalar[k] == 0 && e.pdf == 0;
    }
    // Both the kernel's lanes and the scalar code's occur, and the kernel's unlit side too,
    // or the comparison proves little.
    EXPECT_TRUE(in_kernel > n / 10 && in_kernel < n - n / 10) << in_kernel;
    EXPECT_GT(unlit, n / 100) << unlit;
  }
  }
  batched::use_target(0);
}

// With no emissive triangle there is nothing for the kernel: every lane is the scalar code's.
TEST(LightLanes, LeaveEveryLaneToTheScalarCodeWithoutEmitters) {
  Scene scene = lit_scene();
  scene.meshes.clear();
  const Lights lights(scene);
  SplitMix64 rng(7);
  const size_t n = 37;
  ScatterLanes l;
  l.make_room(n);
  for (size_t k = 0; k < n; ++k) {
    l.p[k] = glm::vec3(uniform(rng), uniform(rng), uniform(rng));
    l.choices[k] = {uniform(rng), uniform(rng)}, l.light_point[k] = {uniform(rng), uniform(rng)};
    l.light_emitter[k] = 0;  // what a batch before could have left
  }
  const std::vector<Point2> points(l.light_point.begin(), l.light_point.begin() + n);
  lights.sample(l, n);
  for (size_t k = 0; k < n; ++k) {
    const LightSample e = lights.sample(l.choices[k].x, points[k], l.p[k], l.time[k]);
    EXPECT_TRUE(l.light_delta[k]) << k;
    expect_bits(l.light_radiance[k], e.radiance, std::to_string(k));
    EXPECT_EQ(l.light_pdf[k], e.pdf) << k;
  }
}

}  // namespace
}  // namespace pmj
