#include "render/lights.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "render/geometry.h"
#include "render/spherical_triangle.h"
#include "render/warps.h"

namespace pmj {

namespace {

constexpr double pi = std::numbers::pi;

// The unit directions from `from` to the corners of triangle p0, p0 + edge1, p0 + edge2, and
// the solid angle they span, if the triangle is sampled by solid angle.
struct Subtended {
  glm::dvec3 a, b, c;
  double area;
};

template <class Shape>
std::optional<Subtended> subtended(const Shape& t, const glm::vec3& from) {
  // A light seen from far off, or nearly edge on, falls below the lower bound, and a bound
  // settles that without the arctangent. The solid angle is the integral over the triangle
  // of h / r^3, where h is the distance from `from` to the triangle's plane and r the
  // distance to the point. Every point lies within the radius of the corners' centroid, so r
  // is at least the centroid's distance less that radius, and at least h: the solid angle is
  // at most area h / nearest^3. (Margin for rounding.)
  const glm::dvec3 origin(from), to_centroid = t.centroid - origin;
  const double h = std::abs(glm::dot(to_centroid, glm::dvec3(t.normal)));
  const double nearest = std::max(glm::length(to_centroid) - t.radius, h);
  if (nearest > 0 && t.area * h < 0.99 * min_spherical_area * nearest * nearest * nearest) return std::nullopt;
  const glm::dvec3 a = glm::dvec3(t.p0) - origin, b = a + glm::dvec3(t.edge1), c = a + glm::dvec3(t.edge2);
  const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  if (!(la > 0 && lb > 0 && lc > 0)) return std::nullopt;
  Subtended s{a / la, b / lb, c / lc, 0.0};
  s.area = spherical_triangle_area(s.a, s.b, s.c);
  if (!(s.area >= min_spherical_area && s.area <= max_spherical_area)) return std::nullopt;
  return s;
}

// The index of the first entry of the ascending `cdf` above `u` (or, u not a number, 0),
// clamped to the last. Halving without branches: u is random, and std::upper_bound's
// branches mispredicted half the time (a tenth of the light sample's cost).
size_t find_interval(const double* begin, const double* end, double u) {
  const double* base = begin;
  for (size_t n = size_t(end - begin); n > 1; n -= n / 2) base = base[n / 2] <= u ? base + n / 2 : base;
  return std::min(size_t(base - begin) + (*base <= u), size_t(end - begin) - 1);
}

// u rescaled over interval k of `cdf` (which starts at `first`): uniform again, below 1.
float rescaled(const double* cdf, size_t first, size_t k, float u) {
  const double low = k > first ? cdf[k - 1] : 0.0;
  return std::min(float((u - low) / (cdf[k] - low)), 0x1.fffffep-1f);
}

// The spot's falloff as KHR_lights_punctual gives it: smooth from the inner cone's edge to
// the outer's, on the cosine of the angle from its axis.
float spot_falloff(const PunctualLight& light, float cos_axis) {
  const float scale = 1.0f / std::max(1e-3f, light.cos_inner - light.cos_outer);
  const float t = std::clamp((cos_axis - light.cos_outer) * scale, 0.0f, 1.0f);
  return t * t;
}

double punctual_power(const PunctualLight& light, double scene_radius) {
  const double lum = luminance(light.intensity);
  switch (light.type) {
    case PunctualLight::Type::point: return 4 * pi * lum;
    case PunctualLight::Type::spot: return 2 * pi * (1 - 0.5 * (light.cos_inner + light.cos_outer)) * lum;
    case PunctualLight::Type::directional: return pi * scene_radius * scene_radius * lum;
  }
  return 0;  // not reached: every case returns
}

double bounding_radius(const Scene& scene) {
  return std::max(0.5 * glm::length(glm::dvec3(scene.bounds_max) - glm::dvec3(scene.bounds_min)), 1e-3);
}

}  // namespace

Lights::Shape::Shape(glm::vec3 p0, glm::vec3 edge1, glm::vec3 edge2)
    : p0(p0), edge1(edge1), edge2(edge2), normal(robust_normalize(cross())), area(0.5f * robust_length(cross())) {
  const glm::dvec3 a(p0), b = a + glm::dvec3(edge1), c = a + glm::dvec3(edge2);
  centroid = (a + b + c) / 3.0;
  radius = std::sqrt(std::max({glm::dot(a - centroid, a - centroid), glm::dot(b - centroid, b - centroid),
                               glm::dot(c - centroid, c - centroid)}));
}

Lights::Lights(const Scene& scene) : scene_(scene), index_of_(scene.meshes.size()) {
  std::vector<double> source_power, power;  // power: of each triangle, luminance x area
  for (uint32_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    const Material& material = scene.materials[mesh.material];
    if (!material.emissive()) continue;
    index_of_[m].assign(mesh.triangles.size(), -1);
    // A texture counts with its mean: the choice need not be exact, only its probability known.
    glm::vec3 emission = material.emission;
    if (material.emission_texture.texture >= 0) emission *= scene.textures[material.emission_texture.texture].average();
    const double lum = luminance(emission);
    const size_t first = triangles_.size();
    double mesh_total = 0;
    for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      glm::uvec3 tri = mesh.triangles[t];
      const glm::vec3 p0 = mesh.positions[tri.x];
      const Shape shape{p0, mesh.positions[tri.y] - p0, mesh.positions[tri.z] - p0};
      if (!(shape.area > 0) || !(lum > 0)) continue;
      index_of_[m][t] = int(triangles_.size());
      triangles_.push_back({m, t, shape});
      power.push_back(lum * shape.area);
      mesh_total += power.back();
    }
    if (triangles_.size() == first) continue;
    double running = 0;
    for (size_t k = first; k < triangles_.size(); ++k) triangle_cdf_.push_back((running += power[k]) / mesh_total);
    triangle_cdf_.back() = 1.0;
    sources_.push_back({Source::Kind::mesh, first, triangles_.size()});
    source_power.push_back(pi * mesh_total);
  }
  const double radius = bounding_radius(scene);
  for (size_t i = 0; i < scene.punctual_lights.size(); ++i)
    if (const double p = punctual_power(scene.punctual_lights[i], radius); p > 0) {
      sources_.push_back({Source::Kind::punctual, i, i + 1});
      source_power.push_back(p);
    }
  if (scene.environment) {
    environment_.emplace(*scene.environment);
    if (const double p = pi * radius * radius * environment_->luminance_integral(); p > 0) {
      sources_.push_back({Source::Kind::environment, 0, 0});
      source_power.push_back(p);
    }
  }
  double total = 0;
  for (double p : source_power) total += p;
  double running = 0;
  for (double p : source_power) {
    source_cdf_.push_back((running += p) / total);
    source_probability_.push_back(float(p / total));
  }
  if (!source_cdf_.empty()) source_cdf_.back() = 1.0;
  probability_.resize(triangles_.size());
  for (size_t s = 0; s < sources_.size(); ++s) {
    const Source& source = sources_[s];
    if (source.kind == Source::Kind::environment) environment_probability_ = source_probability_[s];
    if (source.kind != Source::Kind::mesh) continue;
    double mesh_total = 0;
    for (size_t k = source.first; k < source.end; ++k) mesh_total += power[k];
    for (size_t k = source.first; k < source.end; ++k)
      probability_[k] = float(source_power[s] / total * (power[k] / mesh_total));
  }
  for (const Source& source : sources_) {
    const bool mesh = source.kind == Source::Kind::mesh;
    table_.source_first.push_back(mesh ? int32_t(source.first) : -1);
    table_.source_end.push_back(mesh ? int32_t(source.end) : -1);
  }
  table_.source_cdf = source_cdf_, table_.emitter_cdf = triangle_cdf_;
  for (const Emitter& e : triangles_) {
    const Mesh& mesh = scene.meshes[e.mesh];
    const Material& material = scene.materials[mesh.material];
    table_.taken.push_back(!mesh.moving() && material.emission_texture.texture < 0 && !material.masked ? -1 : 0);
    const Shape& s = e.shape;
    for (const glm::vec3 v : {s.p0, s.edge1, s.edge2, s.normal})
      table_.floats.insert(table_.floats.end(), {v.x, v.y, v.z});
    table_.floats.insert(table_.floats.end(), {s.area, probability_[table_.taken.size() - 1], material.emission.x,
                                               material.emission.y, material.emission.z});
    table_.doubles.insert(table_.doubles.end(), {s.centroid.x, s.centroid.y, s.centroid.z, s.radius});
  }
}

// The choice between triangles keeps the areas at shutter open: only its probabilities
// must be known, and they are; the density on a moving triangle takes its area at `time`.
const Lights::Shape& Lights::shape(const Emitter& e, float time, Shape& moved) const {
  const Mesh& mesh = scene_.meshes[e.mesh];
  if (!mesh.moving()) return e.shape;
  const glm::uvec3 tri = mesh.triangles[e.triangle];
  const glm::vec3 p0 = mesh.vertex(tri.x, time);
  return moved = Shape(p0, mesh.vertex(tri.y, time) - p0, mesh.vertex(tri.z, time) - p0);
}

LightSample Lights::sample(float choice, Point2 u, const glm::vec3& from, float time) const {
  const double* cdf = source_cdf_.data();
  const size_t s = find_interval(cdf, cdf + source_cdf_.size(), choice);
  const Source& source = sources_[s];
  switch (source.kind) {
    case Source::Kind::mesh: {
      const double* triangles = triangle_cdf_.data();
      const size_t k = source.first + find_interval(triangles + source.first, triangles + source.end, u.x);
      u.x = rescaled(triangles, source.first, k, u.x);
      return sample_triangle(k, u, from, time);
    }
    case Source::Kind::punctual:
      return sample_punctual(scene_.punctual_lights[source.first], source_probability_[s], from, time);
    case Source::Kind::environment: {
      const EnvironmentLight::Sample e = environment_->sample(u);
      LightSample out;
      out.wi = e.direction, out.position = from + e.direction, out.radiance = e.radiance;
      out.pdf = environment_probability_ * e.pdf, out.infinite = true;
      return out;
    }
  }
  return {};  // not reached: every case returns
}

void Lights::sample(ScatterLanes& l, size_t n) const {
  // The kernel's lanes, then the scalar code's.
  sample_emitters(table_, l, n);
  for (size_t k = 0; k < n; ++k) {
    if (!l.light_scalar[k]) continue;
    const LightSample light = l.light_emitter[k] >= 0
                                  ? sample_triangle(size_t(l.light_emitter[k]), l.light_point[k], l.p[k], l.time[k])
                                  : sample(l.choices[k].x, l.light_point[k], l.p[k], l.time[k]);
    l.light_wi[k] = light.wi, l.light_position[k] = light.position;
    l.light_radiance[k] = light.radiance, l.light_pdf[k] = light.pdf;
    l.light_delta[k] = light.delta ? -1 : 0, l.light_infinite[k] = light.infinite ? -1 : 0;
  }
}

LightSample Lights::sample_triangle(size_t k, Point2 u, const glm::vec3& from, float time) const {
  const Emitter& e = triangles_[k];
  const Mesh& mesh = scene_.meshes[e.mesh];
  const Material& material = scene_.materials[mesh.material];
  Shape moved;
  const Shape& s = shape(e, time, moved);
  const glm::vec3 cross = s.cross(), normal = s.normal;
  glm::vec3 position;
  glm::vec2 b(0.0f);
  float pdf_area;
  if (const auto seen = subtended(s, from)) {
    // The direction meets the triangle's plane at distance t; the density by area is the
    // solid angle's, 1 / area, times |cos| / t^2.
    const SphericalTriangle sphere = spherical_triangle(seen->a, seen->b, seen->c, seen->area);
    const glm::dvec3 d = sample_spherical_triangle(sphere, u), n(cross), origin(from);
    const double t = glm::dot(glm::dvec3(s.p0) - origin, n) / glm::dot(d, n);
    const glm::dvec3 x = origin + t * d;
    if (material.emission_texture.texture >= 0 || material.masked) {  // its barycentrics, to read textures
      const glm::dvec3 r = x - glm::dvec3(s.p0);
      const double n2 = glm::dot(n, n);
      b = {float(glm::dot(glm::cross(r, glm::dvec3(s.edge2)), n) / n2),
           float(glm::dot(glm::cross(glm::dvec3(s.edge1), r), n) / n2)};
    }
    position = glm::vec3(x);
    pdf_area = float(probability_[k] / sphere.area * std::abs(glm::dot(d, glm::dvec3(normal))) / (t * t));
  } else {
    b = uniform_triangle(u);
    position = s.p0 + b.x * s.edge1 + b.y * s.edge2;
    pdf_area = probability_[k] / s.area;
  }
  // The density by solid angle at `from`; only the front face emits.
  LightSample out;
  const glm::vec3 to_light = position - from;
  const float distance2 = glm::dot(to_light, to_light);
  out.wi = to_light * (1.0f / std::sqrt(distance2));  // one division, not three
  out.position = position;
  const float cos_light = -glm::dot(normal, out.wi);
  if (!(cos_light > 0)) return out;
  out.pdf = pdf_area * distance2 / cos_light;
  // A point in a cut-out emits nothing, as a ray through it finds nothing there.
  if (!surface_present(scene_, mesh, mesh.triangles[e.triangle], b.x, b.y)) return out;
  out.radiance = surface_colour(scene_, mesh, mesh.triangles[e.triangle], b.x, b.y, material.emission,
                                material.emission_texture);
  return out;
}

LightSample Lights::sample_punctual(const PunctualLight& light, float probability, const glm::vec3& from,
                                           float time) const {
  LightSample out;
  out.delta = true, out.pdf = probability;
  if (light.type == PunctualLight::Type::directional) {
    out.wi = -light.direction(time), out.position = from + out.wi, out.radiance = light.intensity;
    out.infinite = true;
    return out;
  }
  out.position = light.position(time);
  const glm::vec3 to_light = out.position - from;
  const float distance2 = glm::dot(to_light, to_light);
  if (!(distance2 > 0)) return out.pdf = 0, out;
  out.wi = to_light / std::sqrt(distance2);
  float falloff = 1.0f / distance2;
  // The window KHR_lights_punctual suggests: the light reaches zero at its range, smoothly.
  if (light.range > 0) {
    const float r = distance2 / (light.range * light.range);
    falloff *= std::clamp(1.0f - r * r, 0.0f, 1.0f);
  }
  if (light.type == PunctualLight::Type::spot) falloff *= spot_falloff(light, -glm::dot(light.direction(time), out.wi));
  out.radiance = light.intensity * falloff;
  return out;
}

float Lights::pdf_area(uint32_t mesh, uint32_t triangle, const glm::vec3& from, const glm::vec3& point,
                       float time) const {
  if (index_of_[mesh].empty()) return 0.0f;
  const int k = index_of_[mesh][triangle];
  if (k < 0) return 0.0f;
  Shape moved;
  const Shape& s = shape(triangles_[k], time, moved);
  if (const auto seen = subtended(s, from)) {
    const glm::dvec3 w = glm::dvec3(point) - glm::dvec3(from), n(s.normal);
    const double d2 = glm::dot(w, w);
    return float(probability_[k] / seen->area * std::abs(glm::dot(w, n)) / (d2 * std::sqrt(d2)));
  }
  return probability_[k] / s.area;
}

float Lights::pdf_environment(glm::vec3 direction) const {
  return environment_ ? environment_probability_ * environment_->pdf(direction) : 0.0f;
}

}  // namespace pmj
