// Embree 3 behind a small interface: closest hit and occlusion of single rays, and of
// batches of rays, traced in packets of the machine's native width.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/glm.hpp>

#include "render/geometry.h"
#include "render/scene.h"

namespace pmj {

struct Hit {
  float t;
  uint32_t mesh, triangle;  // mesh is no_hit where the ray hit nothing (batches)
  float u, v;               // barycentrics of vertices 1 and 2
  static constexpr uint32_t no_hit = ~0u;
  bool found() const { return mesh != no_hit; }
};

// A ray of a batch: origin + t direction, t in (0, t_max), at normalised shutter time `time`;
// a camera ray does not see the back faces of single-sided surfaces.
struct Ray {
  glm::vec3 origin, direction;
  float t_max, time;
  bool from_camera = false;
};

// How Embree tests triangles: watertight (its robust mode, in which no ray slips between two
// triangles that share an edge), or its faster default, which can miss at edges.
enum class Intersection { watertight, fast };
inline constexpr Intersection all_intersections[] = {Intersection::watertight, Intersection::fast};
// Why fast: docs/findings/intersection.md.
inline constexpr Intersection default_intersection = Intersection::fast;

std::string_view intersection_name(Intersection intersection);
std::optional<Intersection> parse_intersection(std::string_view name);

// A mesh and the scene it belongs to, for Embree's filter functions.
struct SurfaceOf {
  const Scene* scene;
  const Mesh* mesh;
};

// The largest coordinate magnitude of a triangle's vertices: the scale of the rounding
// error in a point interpolated on it, and in Embree's intersection test against it.
inline float vertex_magnitude(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2) {
  glm::vec3 m = glm::max(glm::max(glm::abs(p0), glm::abs(p1)), glm::abs(p2));
  return glm::max(glm::max(m.x, m.y), m.z);
}

// What a point on a triangle needs of it beyond the point itself: its unit normal (front side
// by winding, geometry.h's face_normal) and its vertex_magnitude.
struct Face {
  glm::vec3 normal;
  float magnitude;
};
inline Face face_of(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2) {
  return {face_normal(p0, p1, p2), vertex_magnitude(p0, p1, p2)};
}

struct SurfaceTable;

// Traces the scene as it stands when constructed, and reads it while tracing (the
// materials of meshes with cut-outs or single-sided faces): the scene must outlive it.
// Single rays are not camera rays.
class RayTracer {
 public:
  explicit RayTracer(const Scene& scene, Intersection intersection = default_intersection);
  ~RayTracer();
  RayTracer(const RayTracer&) = delete;
  RayTracer& operator=(const RayTracer&) = delete;

  // The closest hit along origin + t direction, t in (0, t_max), at normalised shutter
  // time `time`; false if none, or if the ray is not traceable.
  bool intersect(glm::vec3 origin, glm::vec3 direction, Hit& hit,
                 float t_max = std::numeric_limits<float>::infinity(), float time = 0.0f) const;
  bool occluded(glm::vec3 origin, glm::vec3 direction, float t_max, float time = 0.0f) const;
  // The same for a batch, in packets: hits[k] for rays[k] (hits[k].found() false if none);
  // blocked[k] for rays[k]. A lane's result does not depend on the rays beside it.
  void intersect(std::span<const Ray> rays, std::span<Hit> hits) const;
  void occluded(std::span<const Ray> rays, std::span<uint8_t> blocked) const;
  // Lanes per packet: 16 with AVX-512, 8 with AVX2, 4 otherwise (Embree's native widths).
  int packet_width() const { return packet_width_; }
  // The faces of static mesh `mesh`, computed once: every vertex of a path needs its face,
  // and computing it at each hit (a cross product, a square root, a division) made the
  // vertex a tenth of a render's time on anchor cornell, a fortieth with it stored. Empty
  // for a moving mesh, whose faces change with time.
  std::span<const Face> faces(uint32_t mesh) const { return faces_[mesh]; }
  // The meshes as flat tables, for the hits computed in vectors (render/hit_lanes.h).
  const SurfaceTable& surfaces() const { return *surfaces_; }

 private:
  template <int N>
  void intersect_packets(std::span<const Ray> rays, std::span<Hit> hits) const;
  template <int N>
  void occluded_packets(std::span<const Ray> rays, std::span<uint8_t> blocked) const;

  RTCDevice device_;
  RTCScene scene_;
  std::vector<SurfaceOf> filtered_;  // the meshes whose hits Embree asks about
  std::unique_ptr<const SurfaceTable> surfaces_;
  std::vector<std::span<const Face>> faces_;  // into surfaces_
  int packet_width_ = 4;
};

// Whether Embree accepts the ray: finite, every coordinate within about 1.8e18. The loader
// keeps scenes inside that (geometry.h); this is the last guard, for what arithmetic on
// the way could still make of a ray. An untraceable ray hits nothing and is occluded.
bool traceable(glm::vec3 origin, glm::vec3 direction, float t_max);

// The origin for a ray leaving surface point p (on a face with unit geometric normal ng whose
// vertex_magnitude is `magnitude`) in direction d: pushed off along the normal, to d's side,
// by an amount proportional to that magnitude, so that float rounding can never re-hit the
// same face. Scaling by p's own coordinates would not do: a large triangle passing near
// the origin carries errors of the size of its vertices.
//
// The push is magnitude * ray_offset_scale + ray_offset_floor. An interpolated point is off
// by a few ulps of the largest vertex coordinate; 2^-16 relative is far above that and still
// small at scene scale.
constexpr float ray_offset_scale = 0x1p-16f, ray_offset_floor = 0x1p-24f;

inline glm::vec3 offset_ray_origin(glm::vec3 p, glm::vec3 ng, glm::vec3 d, float magnitude) {
  const glm::vec3 n = glm::dot(ng, d) < 0 ? -ng : ng;
  return p + n * (magnitude * ray_offset_scale + ray_offset_floor);
}

// A shadow ray stops this fraction of its length short of the light's own surface.
constexpr float shadow_ray_shortening = 0x1p-10f;

}  // namespace pmj
