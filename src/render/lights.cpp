#include "render/lights.h"

#include <algorithm>

#include <optional>

#include "render/geometry.h"
#include "render/spherical_triangle.h"
#include "render/warps.h"

namespace pmj {

namespace {

// Solid angles, in steradians, outside which a triangle is sampled by area. Below the lower
// (a light some 10 degrees across) area sampling is nearly as good and costs less: on
// anchor cornell, solid angle sampling down to 1e-3 sr cut the RMSE by 4% for 22% more CPU
// time, down to 0.1 sr by 2% for 8%; on anchor checker by about 30% for 32% and 16%.
// Above the upper, Arvo's map squeezes the strata near the horizon.
constexpr double min_spherical_area = 0.1, max_spherical_area = 6.0;

// The unit directions from `from` to the corners of triangle p0, p0 + edge1, p0 + edge2, and
// the solid angle they span, if the triangle is sampled by solid angle.
struct Subtended {
  glm::dvec3 a, b, c;
  double area;
};

template <class Shape>
std::optional<Subtended> subtended(const Shape& t, glm::vec3 from) {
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

// The index of the first entry of the ascending `cdf` above `u`, clamped to the last.
size_t find_interval(const double* begin, const double* end, double u) {
  return std::min(size_t(std::upper_bound(begin, end, u) - begin), size_t(end - begin) - 1);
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
  double total = 0;
  std::vector<double> power, mesh_power;
  for (uint32_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    const Material& material = scene.materials[mesh.material];
    if (!material.emissive()) continue;
    index_of_[m].assign(mesh.triangles.size(), -1);
    // Luminance (Rec. 709) times area: the triangle's share of the emitted power. A texture
    // counts with its mean; the choice need not be exact, only its probability known.
    glm::vec3 emission = material.emission;
    if (material.emission_texture.texture >= 0) emission *= scene.textures[material.emission_texture.texture].average();
    double luminance = 0.2126 * emission.x + 0.7152 * emission.y + 0.0722 * emission.z;
    const size_t first = triangles_.size();
    double mesh_total = 0;
    for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      glm::uvec3 tri = mesh.triangles[t];
      const glm::vec3 p0 = mesh.positions[tri.x];
      const Shape shape{p0, mesh.positions[tri.y] - p0, mesh.positions[tri.z] - p0};
      const float area = shape.area;
      if (!(area > 0) || !(luminance > 0)) continue;
      index_of_[m][t] = int(triangles_.size());
      triangles_.push_back({m, t, shape});
      power.push_back(luminance * area);
      mesh_total += power.back();
    }
    if (triangles_.size() == first) continue;
    double running = 0;
    for (size_t k = first; k < triangles_.size(); ++k) triangle_cdf_.push_back((running += power[k]) / mesh_total);
    triangle_cdf_.back() = 1.0;
    meshes_.push_back({first, triangles_.size()});
    mesh_power.push_back(mesh_total);
    total += mesh_total;
  }
  double running = 0;
  for (double p : mesh_power) mesh_cdf_.push_back((running += p) / total);
  if (!mesh_cdf_.empty()) mesh_cdf_.back() = 1.0;
  for (double p : power) probability_.push_back(float(p / total));
}

// The choice between triangles keeps the areas at shutter open: only its probabilities
// must be known, and they are; the density on a moving triangle takes its area at `time`.
Lights::Shape Lights::shape(const Emitter& e, float time) const {
  const Mesh& mesh = scene_.meshes[e.mesh];
  if (!mesh.moving()) return e.shape;
  const glm::uvec3 tri = mesh.triangles[e.triangle];
  const glm::vec3 p0 = mesh.vertex(tri.x, time);
  return {p0, mesh.vertex(tri.y, time) - p0, mesh.vertex(tri.z, time) - p0};
}

size_t Lights::choose(float choice, float& u) const {
  const EmissiveMesh& m = meshes_[find_interval(mesh_cdf_.data(), mesh_cdf_.data() + mesh_cdf_.size(), choice)];
  const double* cdf = triangle_cdf_.data();
  const size_t k = m.first + find_interval(cdf + m.first, cdf + m.end, u);
  // u rescaled over the triangle's interval is uniform again, and kept below 1.
  const double low = k > m.first ? cdf[k - 1] : 0.0;
  u = std::min(float((u - low) / (cdf[k] - low)), 0x1.fffffep-1f);
  return k;
}

LightSample Lights::sample(float choice, Point2 u, glm::vec3 from, float time) const {
  const size_t k = choose(choice, u.x);
  const Emitter& e = triangles_[k];
  const Mesh& mesh = scene_.meshes[e.mesh];
  const Material& material = scene_.materials[mesh.material];
  const Shape s = shape(e, time);
  const glm::vec3 cross = s.cross(), normal = s.normal;
  glm::vec3 position;
  glm::vec2 b(0.0f);
  float pdf;
  if (const auto seen = subtended(s, from)) {
    // The direction meets the triangle's plane at distance t; the density by area is the
    // solid angle's, 1 / area, times |cos| / t^2.
    const SphericalTriangle sphere = spherical_triangle(seen->a, seen->b, seen->c, seen->area);
    const glm::dvec3 d = sample_spherical_triangle(sphere, u), n(cross), origin(from);
    const double t = glm::dot(glm::dvec3(s.p0) - origin, n) / glm::dot(d, n);
    const glm::dvec3 x = origin + t * d;
    if (material.emission_texture.texture >= 0) {  // its barycentrics, to read the texture
      const glm::dvec3 r = x - glm::dvec3(s.p0);
      const double n2 = glm::dot(n, n);
      b = {float(glm::dot(glm::cross(r, glm::dvec3(s.edge2)), n) / n2),
           float(glm::dot(glm::cross(glm::dvec3(s.edge1), r), n) / n2)};
    }
    position = glm::vec3(x);
    pdf = float(probability_[k] / sphere.area * std::abs(glm::dot(d, glm::dvec3(normal))) / (t * t));
  } else {
    b = uniform_triangle(u);
    position = s.p0 + b.x * s.edge1 + b.y * s.edge2;
    pdf = probability_[k] / s.area;
  }
  return {position, normal,
          surface_colour(scene_, mesh, mesh.triangles[e.triangle], b.x, b.y, material.emission, material.emission_texture),
          pdf};
}

float Lights::pdf_area(uint32_t mesh, uint32_t triangle, glm::vec3 from, glm::vec3 point, float time) const {
  if (index_of_[mesh].empty()) return 0.0f;
  const int k = index_of_[mesh][triangle];
  if (k < 0) return 0.0f;
  const Shape s = shape(triangles_[k], time);
  if (const auto seen = subtended(s, from)) {
    const glm::dvec3 w = glm::dvec3(point) - glm::dvec3(from), n(s.normal);
    const double d2 = glm::dot(w, w);
    return float(probability_[k] / seen->area * std::abs(glm::dot(w, n)) / (d2 * std::sqrt(d2)));
  }
  return probability_[k] / s.area;
}

}  // namespace pmj
