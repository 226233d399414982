// The scene's emitters: triangles with an emissive material, KHR_lights_punctual's point,
// spot and directional lights, and the environment. One is chosen in proportion to its
// power (area lights: pi x luminance x area; point: 4 pi x luminance of its intensity; spot:
// that over the solid angle of its cone, up to the middle of its falloff; directional and
// environment: what crosses the disk of the scene's bounding sphere, pi r^2 x luminance
// of their irradiance, or of the radiance integrated over the sphere). The choice is made in
// two steps, so that a light's point keeps the stratification of its 2D sample: a separate
// number picks the light (an emissive mesh counts as one), and for a mesh the sample's own x
// picks the triangle within it and is then rescaled to place the point (a square light of
// two triangles is sampled as one square). On a triangle, the point is uniform in the solid
// angle it subtends from the point being lit (src/render/spherical_triangle.h), which takes
// the light's cosine and 1/r^2 out of the estimate; where that angle is small (little to
// gain) or nearly a hemisphere (the map degenerates), the point is uniform by area. The
// environment is sampled by its map (render/environment_light.h).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "render/environment_light.h"
#include "render/light_lanes.h"
#include "render/scatter.h"
#include "render/scene.h"
#include "samplers/point.h"

namespace pmj {

// Solid angles, in steradians, outside which a triangle is sampled by area. Below the lower
// (a light some 10 degrees across) area sampling is nearly as good and costs less: on
// anchor cornell, solid angle sampling down to 1e-3 sr cut the RMSE by 4% for 22% more CPU
// time, down to 0.1 sr by 2% for 8%; on anchor checker by about 30% for 32% and 16%.
// Above the upper, Arvo's map squeezes the strata near the horizon.
inline constexpr double min_spherical_area = 0.1, max_spherical_area = 6.0;

struct LightSample {
  glm::vec3 wi{0.0f};        // unit, from the lit point toward the light
  glm::vec3 position{0.0f};  // on a light at a finite distance: where the shadow ray ends
  glm::vec3 radiance{0.0f};  // arriving along wi; from a point or directional light, the
                             // irradiance it gives a surface facing it
  float pdf = 0;             // by solid angle, the choice included; for those lights the
                             // choice's probability alone; 0: no sample
  bool delta = false;        // a point or directional light: no other strategy finds it
  bool infinite = false;     // directional or environment: the shadow ray has no end
};

class Lights {
 public:
  explicit Lights(const Scene& scene);

  bool empty() const { return sources_.empty(); }
  // `choice` picks the light, `u` the point on it, as seen from `from`, at normalised
  // shutter time `time`. (Points by reference: the callers' are in memory already, and a
  // vec3 passed by value makes a round trip through the stack that stalls its loads.)
  LightSample sample(float choice, Point2 u, const glm::vec3& from, float time = 0.0f) const;
  // The same for lanes[0, n): sample(choices[k].x, light_point[k], p[k], time[k]) into the
  // light_* fields of each, with the same bits, most in vectors (render/light_lanes.h).
  // light_point's x, light_emitter and light_scalar are overwritten on the way.
  void sample(ScatterLanes& lanes, size_t n) const;
  // The area density with which sample() returns `point` on (mesh, triangle) from `from`.
  float pdf_area(uint32_t mesh, uint32_t triangle, const glm::vec3& from, const glm::vec3& point,
                 float time = 0.0f) const;
  // The solid-angle density with which sample() returns the environment in `direction`.
  float pdf_environment(glm::vec3 direction) const;

 private:
  // A triangle as a corner and the edges from it, with what sampling asks of it every time:
  // its unit normal and area, and the sphere about its corners' centroid that holds it.
  struct Shape {
    glm::vec3 p0, edge1, edge2;
    glm::vec3 normal;
    float area;
    glm::dvec3 centroid;
    double radius;
    Shape() = default;
    Shape(glm::vec3 p0, glm::vec3 edge1, glm::vec3 edge2);
    glm::vec3 cross() const { return glm::cross(edge1, edge2); }
  };
  struct Emitter {
    uint32_t mesh, triangle;
    // At shutter open, and for good when the mesh is static (sampling then reads no mesh).
    Shape shape;
  };
  // What the first choice picks: an emissive mesh (its triangles triangles_[first, end)), a
  // punctual light (scene.punctual_lights[first]) or the environment.
  struct Source {
    enum class Kind { mesh, punctual, environment } kind;
    size_t first, end;
  };

  // The emitter at `time`: its shape at shutter open, unless its mesh moves, when it is
  // made in `moved`.
  const Shape& shape(const Emitter& e, float time, Shape& moved) const;
  LightSample sample_triangle(size_t k, Point2 u, const glm::vec3& from, float time) const;
  LightSample sample_punctual(const PunctualLight& light, float probability, const glm::vec3& from, float time) const;

  const Scene& scene_;
  std::vector<Emitter> triangles_;
  std::vector<double> triangle_cdf_;   // cumulative power within each mesh, ending at 1 in each
  std::vector<Source> sources_;
  std::vector<double> source_cdf_;     // cumulative power over the sources, ending at 1
  std::vector<float> source_probability_;
  std::vector<float> probability_;     // of each emitter: of its mesh times its share there
  std::vector<std::vector<int>> index_of_;  // [mesh][triangle] -> emitter, or -1
  std::optional<EnvironmentLight> environment_;
  EmitterTable table_;  // the emitters and choices as the vector kernel reads them
  float environment_probability_ = 0;
};

}  // namespace pmj
