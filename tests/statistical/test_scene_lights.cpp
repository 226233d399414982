// The lights besides emissive triangles against closed forms: KHR_lights_punctual's point,
// spot and directional lights over a floor, a floor and a sphere under a constant
// environment, a floor under an environment map (for every light strategy), and the map's
// sampling distribution against its density.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "render/environment_light.h"
#include "render/integrator.h"
#include "samplers/hash.h"
#include "samplers/bits.h"
#include "support/path_estimates.h"

namespace pmj {
namespace {

constexpr double pi = std::numbers::pi;
constexpr float albedo = 0.5f;

Mesh floor_mesh() {
  Mesh mesh;
  mesh.name = "floor";
  mesh.positions = {{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};  // facing up
  return mesh;
}

// A UV sphere of flat triangles facing out: convex, so that every direction above a face
// leaves it for the environment.
Mesh sphere_mesh(float radius, int rings, int segments) {
  Mesh mesh;
  mesh.name = "sphere";
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = pi * r / rings, phi = 2 * pi * s / segments;
      mesh.positions.emplace_back(radius * std::sin(theta) * std::cos(phi), radius * std::cos(theta),
                                  radius * std::sin(theta) * std::sin(phi));
    }
  auto at = [&](int r, int s) { return uint32_t(r * segments + (s % segments)); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      if (r > 0) mesh.triangles.push_back({at(r, s), at(r, s + 1), at(r + 1, s)});
      if (r + 1 < rings) mesh.triangles.push_back({at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
    }
  return mesh;
}

Scene grey_scene(std::vector<Mesh> meshes) {
  Scene scene;
  Material grey;
  grey.albedo = glm::vec3(albedo);
  scene.materials = {grey};
  scene.meshes = std::move(meshes);
  scene.bounds_min = glm::vec3(-10, -1, -10), scene.bounds_max = glm::vec3(10, 1, 10);
  return scene;
}

PunctualLight punctual(PunctualLight::Type type, glm::vec3 position, glm::vec3 direction, float intensity) {
  PunctualLight light;
  light.type = type;
  light.intensity = glm::vec3(intensity);
  light.positions = {position}, light.directions = {glm::normalize(direction)};
  return light;
}

struct Lit {
  Scene scene;
  RayTracer tracer;
  Lights lights;
  explicit Lit(Scene s) : scene(std::move(s)), tracer(scene), lights(scene) {}
  SceneView view() const { return {scene, tracer, lights}; }
  // Where a ray from `origin` along `direction` meets the scene, as the integrator puts it.
  glm::vec3 hit_point(glm::vec3 origin, glm::vec3 direction) const {
    Hit hit;
    EXPECT_TRUE(tracer.intersect(origin, direction, hit));
    return origin + hit.t * direction;
  }
};

// The tolerance of the statistical comparisons: four standard errors of the mean of 32
// trials (a false alarm in about 2700 per comparison with 31 degrees of freedom) plus 1e-5
// relative for float rounding.
constexpr uint32_t trials = 32;
double tolerance(const test::Estimate& e, double expected) { return 4 * e.standard_error + 1e-5 * std::abs(expected); }

// A point light, a spot (under it, in its falloff and outside its cone) and a directional
// light over a floor: the reflected radiance is albedo / pi x the irradiance each gives,
// I cos / d^2 (times the spot's falloff and the range's window) or E cos. Only light sampling
// finds them, and with a single light it is exact: the spread is rounding.
TEST(PunctualLights, MatchTheirIrradianceOverAFloor) {
  const glm::vec3 down(0, -1, 0);
  struct Case {
    const char* name;
    PunctualLight light;
    glm::vec3 at;  // on the floor
  };
  PunctualLight ranged = punctual(PunctualLight::Type::point, {0, 2, 0}, down, 8);
  ranged.range = 4;
  PunctualLight spot = punctual(PunctualLight::Type::spot, {0, 2, 0}, down, 5);
  spot.cos_inner = std::cos(0.3f), spot.cos_outer = std::cos(0.6f);
  const std::vector<Case> cases = {
      {"point below", punctual(PunctualLight::Type::point, {0, 2, 0}, down, 8), {0, 0, 0}},
      {"point aside", punctual(PunctualLight::Type::point, {0, 2, 0}, down, 8), {3, 0, 1}},
      {"point with range", ranged, {1.5f, 0, 0}},
      {"point beyond range", ranged, {5, 0, 0}},
      {"spot inside", spot, {0.3f, 0, 0}},
      {"spot in its falloff", spot, {0.9f, 0, 0}},
      {"spot outside", spot, {2, 0, 0}},
      {"directional", punctual(PunctualLight::Type::directional, {0, 5, 0}, {0.6f, -0.8f, 0}, 3), {1, 0, 2}},
  };
  for (const Case& c : cases) {
    Scene scene = grey_scene({floor_mesh()});
    scene.punctual_lights = {c.light};
    const Lit lit(std::move(scene));
    const glm::vec3 origin = c.at + glm::vec3(0, 0.5f, 0);
    const glm::dvec3 p(lit.hit_point(origin, down));
    double irradiance;
    if (c.light.type == PunctualLight::Type::directional) {
      irradiance = 3 * 0.8;
    } else {
      const glm::dvec3 to_light = glm::dvec3(c.light.positions[0]) - p;
      const double d2 = glm::dot(to_light, to_light), cos_surface = to_light.y / std::sqrt(d2);
      irradiance = c.light.intensity.x * cos_surface / d2;
      if (c.light.range > 0) irradiance *= std::clamp(1 - std::pow(d2 / (c.light.range * c.light.range), 2), 0.0, 1.0);
      if (c.light.type == PunctualLight::Type::spot) {
        const double cos_axis = to_light.y / std::sqrt(d2);
        const double t = std::clamp((cos_axis - c.light.cos_outer) / (c.light.cos_inner - c.light.cos_outer), 0.0, 1.0);
        irradiance *= t * t;
      }
    }
    const double expected = albedo / pi * irradiance;
    const test::Estimate e = test::estimate_radiance(lit.view(), make_sequence("pmj02", 5), origin, down,
                                                     {3, 0, LightStrategy::mis}, 4, 64);
    EXPECT_NEAR(e.mean, expected, 1e-5 * expected + 1e-9) << c.name;
  }
}

// Under a constant environment L, a convex Lambertian surface sends back albedo x L: the
// floor, and every face of a sphere (seen at its centre, near its rim, and missed, where the
// camera sees L itself), for every strategy and with a point light added to the mix (whose
// share adds, and whose presence changes the light choice's probabilities).
TEST(ConstantEnvironment, IsReflectedAsTheAlbedo) {
  constexpr float radiance = 2.0f;
  for (const bool with_sphere : {false, true}) {
    for (const bool with_point : {false, true}) {
      Scene scene = grey_scene({with_sphere ? sphere_mesh(1, 24, 48) : floor_mesh()});
      scene.environment = Environment{};
      scene.environment->texels = {glm::vec3(radiance)};
      const glm::vec3 light_at(0, 3, 0);
      if (with_point) scene.punctual_lights = {punctual(PunctualLight::Type::point, light_at, {0, -1, 0}, 6)};
      const Lit lit(std::move(scene));
      struct Ray {
        glm::vec3 origin, direction;
      };
      const std::vector<Ray> rays =
          with_sphere ? std::vector<Ray>{{{0, 0, 5}, {0, 0, -1}}, {{0.9f, 0, 5}, {0, 0, -1}}, {{2, 0, 5}, {0, 0, -1}}}
                      : std::vector<Ray>{{{0, 0.5f, 0}, {0, -1, 0}}, {{4, 0.5f, 3}, {0, -1, 0}}};
      for (const Ray& ray : rays) {
        Hit hit;
        const bool hits = lit.tracer.intersect(ray.origin, ray.direction, hit);
        double expected = hits ? albedo * radiance : radiance;
        if (hits && with_point) {
          const glm::vec3 p = ray.origin + hit.t * ray.direction;
          glm::vec3 n = glm::normalize(p);  // of the sphere's face only roughly: seen from above, its light
          if (!with_sphere) n = {0, 1, 0};
          const glm::dvec3 to_light = glm::dvec3(light_at - p);
          const double d2 = glm::dot(to_light, to_light);
          // The point light is blocked by nothing: the floor's points and the sphere's face
          // toward +z at mid-height see it at a grazing angle or not at all.
          const double cosine = glm::dot(glm::dvec3(n), to_light) / std::sqrt(d2);
          if (!with_sphere) expected += albedo / pi * 6 * cosine / d2;
          else continue;  // the faceted sphere's normal is not the smooth one: left to the floor
        }
        for (LightStrategy strategy : {LightStrategy::mis, LightStrategy::light_only, LightStrategy::bsdf_only}) {
          if (with_point && strategy == LightStrategy::bsdf_only) continue;  // no direction finds a point light
          const test::Estimate e = test::estimate_radiance(lit.view(), make_sequence("sobol-owen", 9), ray.origin,
                                                           ray.direction, {3, 0, strategy}, trials, 256);
          EXPECT_NEAR(e.mean, expected, tolerance(e, expected))
              << (with_sphere ? "sphere" : "floor") << (with_point ? " with a point light" : "") << ", ray from "
              << ray.origin.x << ", strategy " << int(strategy) << ", standard error " << e.standard_error;
        }
      }
    }
  }
}

// A 32 x 16 map of random texels with a bright sun of two texels, turned about +y.
Environment sun_map(float rotation) {
  Environment e;
  e.width = 32, e.height = 16, e.rotation = rotation;
  e.texels.resize(size_t(e.width) * e.height);
  SplitMix64 rng(11);
  for (glm::vec3& t : e.texels)
    t = glm::vec3(to_unit_float(rng.next_u32()), to_unit_float(rng.next_u32()), to_unit_float(rng.next_u32()));
  e.texels[3 * 32 + 20] = e.texels[3 * 32 + 21] = glm::vec3(60, 50, 40);
  e.description = "test sun";
  return e;
}

// The irradiance on an upward surface under a map: its texels are constant, so the integral
// of L cos over each texel of the upper half is exact: L dphi (sin^2 theta1 - sin^2 theta0)/2.
double upward_irradiance(const Environment& e) {
  double sum = 0;
  for (int row = 0; row < e.height / 2; ++row) {
    const double t0 = pi * row / e.height, t1 = pi * (row + 1) / e.height;
    const double band = (2 * pi / e.width) * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0)) / 2;
    for (int column = 0; column < e.width; ++column) sum += e.texels[size_t(row) * e.width + column].x * band;
  }
  return sum;
}

// The floor under the map: sampling the map (light: by its luminance, or uniformly over the
// sphere), the cosine (BSDF) and both weighed by MIS agree with the exact integral, whatever
// the map's rotation. Uniform light samples find the two-texel sun seldom: 16 times the
// samples keep their error near the others'.
TEST(EnvironmentMap, LightsAFloorAsItsExactIntegralUnderEveryStrategy) {
  for (float rotation : {0.0f, 0.7f}) {
    for (const bool importance : {true, false}) {
      Scene scene = grey_scene({floor_mesh()});
      scene.environment = sun_map(rotation);
      scene.environment->importance_sampled = importance;
      const double expected = albedo / pi * upward_irradiance(*scene.environment);
      const Lit lit(std::move(scene));
      for (LightStrategy strategy : {LightStrategy::mis, LightStrategy::light_only, LightStrategy::bsdf_only}) {
        if (!importance && strategy == LightStrategy::bsdf_only) continue;  // the same as with importance
        const uint32_t count = strategy == LightStrategy::bsdf_only ? 4096 : importance ? 1024 : 16384;
        const test::Estimate e = test::estimate_radiance(lit.view(), make_sequence("pmj02", 4), {1, 0.5f, 2},
                                                         {0, -1, 0}, {3, 0, strategy}, trials, count);
        EXPECT_NEAR(e.mean, expected, tolerance(e, expected))
            << "rotation " << rotation << (importance ? "" : ", uniform light samples") << ", strategy "
            << int(strategy) << ", standard error " << e.standard_error;
      }
    }
  }
}

// A rough metal floor under the map: BSDF directions by the visible normals (mixed with the
// cosine) and by the cosine alone are two unbiased estimates of the same radiance, under
// BSDF sampling alone and under MIS; they agree within four standard errors of their
// difference.
TEST(EnvironmentMap, VisibleNormalAndCosineSamplingAgreeOnAGlossyFloor) {
  Scene scene = grey_scene({floor_mesh()});
  scene.materials[0].metallic = 1, scene.materials[0].specular = 1, scene.materials[0].roughness = 0.5f;
  scene.environment = sun_map(0.3f);
  const Lit lit(std::move(scene));
  const glm::vec3 origin(1, 0.5f, 2), direction = glm::normalize(glm::vec3(0.3f, -1, 0.4f));
  for (LightStrategy strategy : {LightStrategy::mis, LightStrategy::bsdf_only}) {
    PathSettings vndf{3, 0, strategy}, cosine = vndf;
    cosine.visible_normals = false;
    const test::Estimate a = test::estimate_radiance(lit.view(), make_sequence("sobol-owen", 6), origin, direction,
                                                     vndf, trials, 4096);
    const test::Estimate b = test::estimate_radiance(lit.view(), make_sequence("sobol-owen", 7), origin, direction,
                                                     cosine, trials, 4096);
    const double apart = std::hypot(a.standard_error, b.standard_error);
    EXPECT_GT(a.mean, 0.01);
    EXPECT_NEAR(a.mean, b.mean, 4 * apart + 1e-5 * a.mean)
        << "strategy " << int(strategy) << ": vndf " << a.mean << " +- " << a.standard_error << ", cosine " << b.mean
        << " +- " << b.standard_error;
  }
}

// The map's density integrates to 1 over the sphere (midpoint rule in z and phi, where
// d omega = dz dphi), and is what sample() gives with each direction it returns.
TEST(EnvironmentMap, DensityIntegratesToOneAndMatchesItsSamples) {
  for (float rotation : {0.0f, 2.0f}) {
    const Environment map = sun_map(rotation);
    const EnvironmentLight light(map);
    constexpr int nz = 1024, nphi = 2048;
    double integral = 0;
    for (int i = 0; i < nz; ++i)
      for (int j = 0; j < nphi; ++j) {
        const double z = -1 + 2 * (i + 0.5) / nz, phi = 2 * pi * (j + 0.5) / nphi, r = std::sqrt(1 - z * z);
        integral += light.pdf(glm::vec3(float(r * std::cos(phi)), float(z), float(r * std::sin(phi))));
      }
    integral *= (2.0 / nz) * (2 * pi / nphi);
    // The density jumps at texel edges, which the midpoint rule resolves to about a cell in
    // 2^11 along each edge: a few parts in 1e4 here.
    EXPECT_NEAR(integral, 1.0, 2e-3) << "rotation " << rotation;

    SplitMix64 rng(5);
    for (int k = 0; k < 1000; ++k) {
      const EnvironmentLight::Sample s = light.sample({to_unit_float(rng.next_u32()), to_unit_float(rng.next_u32())});
      ASSERT_NEAR(glm::length(s.direction), 1.0f, 1e-5f);
      EXPECT_EQ(s.pdf, light.pdf(s.direction));
      EXPECT_EQ(s.radiance, map.radiance(s.direction));
    }
  }
}

// sample() places directions by the map's luminance times sin(theta): a chi-square test of
// 2^18 samples over the texels (those expecting fewer than 5 pooled) against the shares the
// density gives them.
TEST(EnvironmentMap, SamplesFollowTheMapsLuminance) {
  const Environment map = sun_map(0.3f);
  const EnvironmentLight light(map);
  std::vector<double> weight(map.texels.size());
  double total = 0;
  for (int row = 0; row < map.height; ++row)
    for (int column = 0; column < map.width; ++column) {
      const size_t i = size_t(row) * map.width + column;
      total += weight[i] = luminance(map.texels[i]) * std::sin(pi * (row + 0.5) / map.height);
    }
  constexpr int n = 1 << 18;
  std::vector<double> observed(map.texels.size(), 0);
  SplitMix64 rng(17);
  for (int k = 0; k < n; ++k) {
    const EnvironmentLight::Sample s = light.sample({to_unit_float(rng.next_u32()), to_unit_float(rng.next_u32())});
    const glm::vec2 uv = environment_uv(s.direction, map.rotation);
    const int column = std::min(int(uv.x * map.width), map.width - 1), row = std::min(int(uv.y * map.height), map.height - 1);
    observed[size_t(row) * map.width + column] += 1;
  }
  double chi2 = 0, pooled_expected = 0, pooled_observed = 0;
  int bins = 0;
  for (size_t i = 0; i < weight.size(); ++i) {
    const double expected = n * weight[i] / total;
    if (expected < 5) {
      pooled_expected += expected, pooled_observed += observed[i];
      continue;
    }
    chi2 += (observed[i] - expected) * (observed[i] - expected) / expected;
    ++bins;
  }
  if (pooled_expected > 0) chi2 += (pooled_observed - pooled_expected) * (pooled_observed - pooled_expected) / pooled_expected, ++bins;
  // With dof = bins - 1 (about 511), the 1e-4 upper quantile is near dof + 4.4 sqrt(2 dof).
  const double dof = bins - 1;
  EXPECT_LT(chi2, dof + 4.4 * std::sqrt(2 * dof)) << bins << " bins";
}

}  // namespace
}  // namespace pmj
