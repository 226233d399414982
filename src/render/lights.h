// The scene's emitters: every triangle with an emissive material, chosen in proportion to
// its power. The choice is made in two steps, so that a light's point keeps the
// stratification of its 2D sample: a separate number picks the emissive mesh, and the
// sample's own x picks the triangle within it and is then rescaled to place the point (a
// square light of two triangles is sampled as one square). On the triangle, the point is
// uniform in the solid angle it subtends from the point being lit (src/render/
// spherical_triangle.h), which takes the light's cosine and 1/r^2 out of the estimate; where
// that angle is small (little to gain) or nearly a hemisphere (the map degenerates), the
// point is uniform by area.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "render/scene.h"
#include "samplers/point.h"

namespace pmj {

struct LightSample {
  glm::vec3 position;
  glm::vec3 normal;    // geometric, unit, the emitting (front) side
  glm::vec3 radiance;
  float pdf_area;      // with respect to area, including the choice of triangle
};

class Lights {
 public:
  explicit Lights(const Scene& scene);

  bool empty() const { return triangles_.empty(); }
  // `choice` picks the emissive mesh, `u` the triangle and the point on it, as seen from
  // `from`, at normalised shutter time `time`.
  LightSample sample(float choice, Point2 u, glm::vec3 from, float time = 0.0f) const;
  // The area density with which sample() returns `point` on (mesh, triangle) from `from`.
  float pdf_area(uint32_t mesh, uint32_t triangle, glm::vec3 from, glm::vec3 point, float time = 0.0f) const;

 private:
  // Picks an emitter as sample() does and rescales u over its share, which leaves u uniform
  // again.
  size_t choose(float choice, float& u) const;

  // A triangle as a corner and the edges from it, with what sampling asks of it every time:
  // its unit normal and area, and the sphere about its corners' centroid that holds it.
  struct Shape {
    glm::vec3 p0, edge1, edge2;
    glm::vec3 normal;
    float area;
    glm::dvec3 centroid;
    double radius;
    Shape(glm::vec3 p0, glm::vec3 edge1, glm::vec3 edge2);
    glm::vec3 cross() const { return glm::cross(edge1, edge2); }
  };
  struct Emitter {
    uint32_t mesh, triangle;
    // At shutter open, and for good when the mesh is static (sampling then reads no mesh).
    Shape shape;
  };
  // The emitter at `time`.
  Shape shape(const Emitter& e, float time) const;
  struct EmissiveMesh {
    size_t first, end;  // its triangles: triangles_[first, end)
  };
  const Scene& scene_;
  std::vector<Emitter> triangles_;
  std::vector<double> triangle_cdf_;   // cumulative power within each mesh, ending at 1 in each
  std::vector<EmissiveMesh> meshes_;
  std::vector<double> mesh_cdf_;       // cumulative power over the meshes, ending at 1
  std::vector<float> probability_;     // of each emitter: of its mesh times its share there
  std::vector<std::vector<int>> index_of_;  // [mesh][triangle] -> emitter, or -1
};

}  // namespace pmj
