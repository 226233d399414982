// Direct lighting against a closed form: a Lambertian floor under a square area light, for
// every light strategy and every sequence.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "render/integrator.h"
#include "render/spherical_triangle.h"
#include "support/path_estimates.h"
#include "support/sequence_sampling.h"

namespace pmj {
namespace {

using Quad = std::array<glm::dvec3, 4>;

// Irradiance at x (surface normal n) from a polygon of uniform radiance le, by Lambert's
// formula: each edge (a, b) adds the angle it subtends at x times the cosine between n and
// the normal of the plane through x, a and b.
double lambert_irradiance(const Quad& polygon, glm::dvec3 x, glm::dvec3 n, double le) {
  double sum = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    glm::dvec3 a = polygon[i] - x, b = polygon[(i + 1) % polygon.size()] - x, c = glm::cross(a, b);
    // atan2 keeps the small angles of a distant polygon accurate, where acos would not.
    sum += std::atan2(glm::length(c), glm::dot(a, b)) * glm::dot(n, glm::normalize(c));
  }
  return le / 2 * std::abs(sum);  // the sign only tells which way round x sees the polygon
}

// The same irradiance as the integral of le cos cos' / r^2 over a parallelogram, by the
// midpoint rule on cells x cells.
double midpoint_irradiance(const Quad& polygon, glm::dvec3 x, glm::dvec3 n, double le, int cells) {
  glm::dvec3 e1 = polygon[1] - polygon[0], e2 = polygon[3] - polygon[0], normal = glm::cross(e1, e2);
  double cell_area = glm::length(normal) / (double(cells) * cells), sum = 0;
  normal = glm::normalize(normal);
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      glm::dvec3 d = polygon[0] + (i + 0.5) / cells * e1 + (j + 0.5) / cells * e2 - x;
      double r2 = glm::dot(d, d);
      sum += glm::dot(n, d) * std::abs(glm::dot(normal, d)) / (r2 * r2);
    }
  return le * sum * cell_area;
}

constexpr double albedo = 0.5, emission = 3.0;
constexpr glm::dvec3 up{0, 1, 0};
// A unit square at height 1, wound so that cross(p1 - p0, p2 - p0) points down (-y): the
// side a one-sided emitter lights.
constexpr Quad light{{{-0.5, 1, -0.5}, {0.5, 1, -0.5}, {0.5, 1, 0.5}, {-0.5, 1, 0.5}}};
// 20 x 20, wound the other way round: facing up, towards the light.
constexpr Quad floor_quad{{{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}}};
// Under the light's centre, an edge and a corner, and 2.5 light widths off to the side.
constexpr std::array<glm::dvec3, 4> floor_points{{{0, 0, 0}, {0.5, 0, 0}, {0.5, 0, 0.5}, {3, 0, 0.5}}};

TEST(LambertIrradiance, AgreesWithTheMidpointRule) {
  for (glm::dvec3 x : floor_points) {
    double exact = lambert_irradiance(light, x, up, emission);
    // The integrand is smooth at height 1: 1000^2 cells leave an error near 1e-7.
    EXPECT_NEAR(midpoint_irradiance(light, x, up, emission, 1000), exact, 1e-4 * exact)
        << "at " << x.x << ", " << x.z;
  }
}

Mesh quad_mesh(const char* name, const Quad& corners, uint32_t material) {
  Mesh mesh;
  mesh.name = name;
  for (glm::dvec3 c : corners) mesh.positions.emplace_back(c);
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};  // both wound as the quad
  mesh.material = material;
  return mesh;
}

Material material(const char* name, double reflectance, double radiance) {
  Material m;
  m.name = name;
  m.albedo = glm::vec3(float(reflectance));
  m.emission = glm::vec3(float(radiance));
  return m;
}

struct FloorUnderLight {
  Scene scene;
  RayTracer tracer;
  Lights lights;

  static Scene build() {
    Scene s;
    s.materials = {material("floor", albedo, 0), material("light", 0, emission)};
    s.meshes = {quad_mesh("floor", floor_quad, 0), quad_mesh("light", light, 1)};
    return s;
  }
  FloorUnderLight() : scene(build()), tracer(scene), lights(scene) {}
  SceneView view() const { return {scene, tracer, lights}; }

  // The hit point as the integrator computes it, from the barycentrics.
  glm::vec3 point(const Hit& hit) const {
    const Mesh& mesh = scene.meshes[hit.mesh];
    glm::uvec3 tri = mesh.triangles[hit.triangle];
    return (1 - hit.u - hit.v) * mesh.positions[tri.x] + hit.u * mesh.positions[tri.y] +
           hit.v * mesh.positions[tri.z];
  }
};

class DirectLighting : public testing::TestWithParam<std::string> {};

// Paths (camera to floor, floor to light) see the reflected direct light a / pi * E(x) under
// every strategy. They may have three segments, so that the floor is not the last vertex,
// where light sampling would take the full weight, and MIS weighs both strategies there; the
// light's black surface ends them. The tolerance is four standard errors of the mean of
// 32 trials (with 31 degrees of freedom, a false alarm in 2700 per case, 4% over the 108
// cases) plus 1e-5 relative for float rounding, which is near 1e-7 per sample.
TEST_P(DirectLighting, MatchesLambertPolygonIrradiance) {
  constexpr uint32_t trials = 32;
  const FloorUnderLight scene;
  const Sequence sequence = make_sequence(GetParam(), 7);
  for (LightStrategy strategy : {LightStrategy::mis, LightStrategy::light_only, LightStrategy::bsdf_only}) {
    // BSDF sampling reaches the light with probability p = E / (pi Le), 0.24 under its centre
    // and 0.003 at the far point, which makes its estimate binomial with relative standard
    // error sqrt((1 - p) / (p n)): four times the samples bring that to 0.5% and 4.7% for
    // random (the QMC sequences: 0.05%-0.2% and 1.3%-3.5%), where light sampling reaches
    // 0.1%-0.3% with 1024.
    const uint32_t count = strategy == LightStrategy::bsdf_only ? 4096 : 1024;
    for (glm::dvec3 x : floor_points) {
      // Straight down from below the light, so that nothing but the floor is in the way. The
      // closed form is taken where the integrator puts the hit, a few ulps from x.
      glm::vec3 origin = glm::vec3(x) + glm::vec3(0, 0.5f, 0), direction(0, -1, 0);
      Hit hit;
      ASSERT_TRUE(scene.tracer.intersect(origin, direction, hit));
      ASSERT_EQ(hit.mesh, 0u);
      glm::dvec3 p(scene.point(hit));
      double expected = albedo / std::numbers::pi * lambert_irradiance(light, p, up, emission);
      auto [mean, se] =
          test::estimate_radiance(scene.view(), sequence, origin, direction, {3, 0, strategy}, trials, count);
      EXPECT_NEAR(mean, expected, 4 * se + 1e-5 * expected)
          << "strategy " << int(strategy) << ", at " << x.x << ", " << x.z << ", standard error " << se;
    }
  }
}

// The light with its half x < 0 cut out by its base colour texture's alpha (alphaMode MASK):
// every strategy sees the light of the half left, light sampling's points in the cut-out
// emitting nothing and BSDF-sampled rays passing through it. Tolerance as above.
TEST(DirectLighting, ACutOutEmitterLightsAsWhatIsLeftOfIt) {
  constexpr uint32_t trials = 32;
  FloorUnderLight cut;
  Scene& scene = cut.scene;
  Material& emitter = scene.materials[1];
  emitter.masked = true;
  emitter.albedo_texture.texture = 0;
  Texture alpha_ramp;  // alpha 0 then 1: bilinear alpha reaches 0.5 at u = 0.5, x = 0
  alpha_ramp.width = 2, alpha_ramp.height = 1;
  alpha_ramp.texels = {glm::vec3(0.0f), glm::vec3(0.0f)};
  alpha_ramp.alpha = {0.0f, 1.0f};
  alpha_ramp.wrap_s = alpha_ramp.wrap_t = Wrap::clamp;
  scene.textures = {alpha_ramp};
  scene.meshes[1].uvs = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};  // u = x + 1/2
  const RayTracer tracer(scene);
  const Lights lights(scene);
  const SceneView view{scene, tracer, lights};
  constexpr Quad left{{{0, 1, -0.5}, {0.5, 1, -0.5}, {0.5, 1, 0.5}, {0, 1, 0.5}}};
  const Sequence sequence = make_sequence("pmj02", 8);
  for (LightStrategy strategy : {LightStrategy::mis, LightStrategy::light_only, LightStrategy::bsdf_only}) {
    const uint32_t count = strategy == LightStrategy::bsdf_only ? 4096 : 1024;
    for (glm::dvec3 x : floor_points) {
      const glm::vec3 origin = glm::vec3(x) + glm::vec3(0, 0.5f, 0), direction(0, -1, 0);
      Hit hit;
      ASSERT_TRUE(tracer.intersect(origin, direction, hit));
      const double expected =
          albedo / std::numbers::pi * lambert_irradiance(left, glm::dvec3(cut.point(hit)), up, emission);
      auto [mean, se] = test::estimate_radiance(view, sequence, origin, direction, {3, 0, strategy}, trials, count);
      EXPECT_NEAR(mean, expected, 4 * se + 1e-5 * expected)
          << "strategy " << int(strategy) << ", at " << x.x << ", " << x.z << ", standard error " << se;
    }
  }
}

// A square light is two triangles; a point on it must keep the stratification of its 2D
// sample, the triangle being picked by that sample's x rather than by a separate number.
// Under the light's centre the irradiance is smooth, so with light sampling alone pmj02's
// error over 32 trials of 1024 samples falls far below random's (measured: about 1/100);
// picking the triangle from another dimension splits the pattern into two random halves
// and leaves it near random's.
TEST(LightSampling, KeepsTheStratificationOfItsSample) {
  const FloorUnderLight scene;
  glm::vec3 origin(0.0f, 0.5f, 0.0f), direction(0, -1, 0);
  const PathSettings settings{2, 0, LightStrategy::light_only};
  auto se = [&](const char* name) {
    return test::estimate_radiance(scene.view(), make_sequence(name, 3), origin, direction, settings, 32, 1024)
        .standard_error;
  };
  EXPECT_LT(se("pmj02"), 0.1 * se("random"));
}

// The light point's density is the solid angle's exactly where the triangle spans 0.1 to 6 sr
// (the renderer's range) and the area's elsewhere, whatever shortcut decides which: checked
// from 40,000 points around and under the light, with spans from 1e-3 sr to nearly 2 pi.
TEST(LightSampling, DensityIsBySolidAngleExactlyInItsRange) {
  const FloorUnderLight scene;
  const Mesh& mesh = scene.scene.meshes[1];
  int by_solid_angle = 0, by_area = 0;
  for (int i = 0; i < 40000; ++i) {
    const double u = (i % 200 + 0.5) / 200, v = (i / 200 + 0.5) / 200;
    // Dense near the light's plane; float, as the renderer's points are.
    const glm::dvec3 from(glm::vec3(12 * u - 6, 1 - 8 * v * v, 3 * v - 1));
    for (uint32_t t = 0; t < 2; ++t) {
      const glm::uvec3 tri = mesh.triangles[t];
      const glm::dvec3 p0(mesh.positions[tri.x]), p1(mesh.positions[tri.y]), p2(mesh.positions[tri.z]);
      const glm::dvec3 point(glm::vec3((p0 + p1 + p2) / 3.0)), normal = glm::normalize(glm::cross(p1 - p0, p2 - p0));
      const double span = spherical_triangle_area(glm::normalize(p0 - from), glm::normalize(p1 - from),
                                                  glm::normalize(p2 - from));
      const glm::dvec3 w = point - from;
      const double d2 = glm::dot(w, w);
      const bool solid = span >= 0.1 && span <= 6.0;
      // Each triangle has half the light's power.
      const double expected = solid ? 0.5 / span * std::abs(glm::dot(w, normal)) / (d2 * std::sqrt(d2)) : 0.5 / 0.5;
      ++(solid ? by_solid_angle : by_area);
      ASSERT_NEAR(scene.lights.pdf_area(1, t, glm::vec3(from), glm::vec3(point)), expected, 1e-5 * expected)
          << "from " << from.x << ", " << from.y << ", " << from.z << " (" << span << " sr)";
    }
  }
  EXPECT_GT(by_solid_angle, 5000);
  EXPECT_GT(by_area, 10000);
}

INSTANTIATE_TEST_SUITE_P(Registry, DirectLighting, testing::ValuesIn(test::all_sequence_names()),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace pmj
