#include "lights.h"

#include <algorithm>

#include "warps.h"

namespace pmj {

namespace {

// The index of the first entry of the ascending `cdf` above `u`, clamped to the last.
size_t find_interval(const double* begin, const double* end, double u) {
  return std::min(size_t(std::upper_bound(begin, end, u) - begin), size_t(end - begin) - 1);
}

}  // namespace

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
      const glm::vec3 p0 = mesh.positions[tri.x], edge1 = mesh.positions[tri.y] - p0,
                      edge2 = mesh.positions[tri.z] - p0, cross = glm::cross(edge1, edge2);
      float area = 0.5f * glm::length(cross);
      if (!(area > 0) || !(luminance > 0)) continue;
      index_of_[m][t] = int(triangles_.size());
      triangles_.push_back({m, t, area, p0, edge1, edge2, glm::normalize(cross)});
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
// must be known, and they are.
float Lights::area(const Emitter& e, float time) const {
  const Mesh& mesh = scene_.meshes[e.mesh];
  if (!mesh.moving()) return e.area;
  glm::uvec3 tri = mesh.triangles[e.triangle];
  glm::vec3 p0 = mesh.vertex(tri.x, time);
  return 0.5f * glm::length(glm::cross(mesh.vertex(tri.y, time) - p0, mesh.vertex(tri.z, time) - p0));
}

LightSample Lights::sample(float choice, Point2 u, float time) const {
  const EmissiveMesh& m = meshes_[find_interval(mesh_cdf_.data(), mesh_cdf_.data() + mesh_cdf_.size(), choice)];
  const double* cdf = triangle_cdf_.data();
  const size_t k = m.first + find_interval(cdf + m.first, cdf + m.end, u.x);
  // u.x rescaled over the triangle's interval is uniform again, and kept below 1.
  const double low = k > m.first ? cdf[k - 1] : 0.0;
  u.x = std::min(float((u.x - low) / (cdf[k] - low)), 0x1.fffffep-1f);
  const Emitter& e = triangles_[k];
  const Mesh& mesh = scene_.meshes[e.mesh];
  const glm::uvec3 tri = mesh.triangles[e.triangle];
  const glm::vec2 b = uniform_triangle(u);
  const Material& material = scene_.materials[mesh.material];
  const glm::vec3 radiance = surface_colour(scene_, mesh, tri, b.x, b.y, material.emission, material.emission_texture);
  if (!mesh.moving()) return {e.p0 + b.x * e.edge1 + b.y * e.edge2, e.normal, radiance, probability_[k] / e.area};
  glm::vec3 p0 = mesh.vertex(tri.x, time), p1 = mesh.vertex(tri.y, time), p2 = mesh.vertex(tri.z, time);
  return {p0 + b.x * (p1 - p0) + b.y * (p2 - p0), glm::normalize(glm::cross(p1 - p0, p2 - p0)), radiance,
          probability_[k] / area(e, time)};
}

float Lights::pdf_area(uint32_t mesh, uint32_t triangle, float time) const {
  if (index_of_[mesh].empty()) return 0.0f;
  int k = index_of_[mesh][triangle];
  return k < 0 ? 0.0f : probability_[k] / area(triangles_[k], time);
}

}  // namespace pmj
