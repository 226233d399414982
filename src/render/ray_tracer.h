// Embree 3 behind a small interface: closest hit and occlusion of single rays.
#pragma once

#include <limits>

#include <embree3/rtcore.h>
#include <glm/glm.hpp>

#include "render/scene.h"

namespace pmj {

struct Hit {
  float t;
  uint32_t mesh, triangle;
  float u, v;  // barycentrics of vertices 1 and 2
};

// How Embree tests triangles: watertight (its robust mode, in which no ray slips between two
// triangles that share an edge), or its faster default, which can miss at edges. The
// renderer is watertight; benchmarks measure what that costs.
enum class Intersection { watertight, fast };

class RayTracer {
 public:
  explicit RayTracer(const Scene& scene, Intersection intersection = Intersection::watertight);
  ~RayTracer();
  RayTracer(const RayTracer&) = delete;
  RayTracer& operator=(const RayTracer&) = delete;

  // The closest hit along origin + t direction, t in (0, t_max), at normalised shutter
  // time `time`; false if none, or if the ray is not traceable.
  bool intersect(glm::vec3 origin, glm::vec3 direction, Hit& hit,
                 float t_max = std::numeric_limits<float>::infinity(), float time = 0.0f) const;
  bool occluded(glm::vec3 origin, glm::vec3 direction, float t_max, float time = 0.0f) const;
  // For benchmarks that measure Embree's packet API on the same scene.
  RTCScene embree_scene() const { return scene_; }
  // The context such calls take: rays of unrelated directions.
  static RTCIntersectContext incoherent_context() {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return context;
  }

 private:
  RTCDevice device_;
  RTCScene scene_;
};

// Whether Embree accepts the ray: finite, every coordinate within about 1.8e18. The loader
// keeps scenes inside that (geometry.h); this is the last guard, for what arithmetic on
// the way could still make of a ray. An untraceable ray hits nothing and is occluded.
bool traceable(glm::vec3 origin, glm::vec3 direction, float t_max);

// The largest coordinate magnitude of a triangle's vertices: the scale of the rounding
// error in a point interpolated on it, and in Embree's intersection test against it.
float vertex_magnitude(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2);

// The origin for a ray leaving surface point p (on a face with unit geometric normal ng whose
// vertex_magnitude is `magnitude`) in direction d: pushed off along the normal, to d's side,
// by an amount proportional to that magnitude, so that float rounding can never re-hit the
// same face. Scaling by p's own coordinates would not do: a large triangle passing near
// the origin carries errors of the size of its vertices.
glm::vec3 offset_ray_origin(glm::vec3 p, glm::vec3 ng, glm::vec3 d, float magnitude);

// The push is magnitude * ray_offset_scale + ray_offset_floor. An interpolated point is off
// by a few ulps of the largest vertex coordinate; 2^-16 relative is far above that and still
// small at scene scale.
constexpr float ray_offset_scale = 0x1p-16f, ray_offset_floor = 0x1p-24f;

// A shadow ray stops this fraction of its length short of the light's own surface.
constexpr float shadow_ray_shortening = 0x1p-10f;

}  // namespace pmj
