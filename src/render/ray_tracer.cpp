#include "render/ray_tracer.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pmj {

namespace {

[[noreturn]] void embree_failed(RTCDevice device, const char* what) {
  throw std::runtime_error(std::string("Embree: ") + what + " failed (error " +
                           std::to_string(int(rtcGetDeviceError(device))) + ")");
}

}  // namespace

RayTracer::RayTracer(const Scene& scene, Intersection intersection) {
  device_ = rtcNewDevice(nullptr);
  if (!device_) embree_failed(nullptr, "creating a device");
  scene_ = rtcNewScene(device_);
  if (intersection == Intersection::watertight) rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    // A moving mesh gives Embree one vertex buffer per time step.
    const auto& steps = mesh.moving() ? mesh.steps : std::vector<std::vector<glm::vec3>>{mesh.positions};
    if (steps.size() > 1) rtcSetGeometryTimeStepCount(geometry, unsigned(steps.size()));
    for (unsigned step = 0; step < steps.size(); ++step) {
      auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
          geometry, RTC_BUFFER_TYPE_VERTEX, step, RTC_FORMAT_FLOAT3, 3 * sizeof(float), steps[step].size()));
      if (!vertices) embree_failed(device_, "allocating geometry");
      for (size_t i = 0; i < steps[step].size(); ++i)
        for (int k = 0; k < 3; ++k) vertices[3 * i + k] = steps[step][i][k];
    }
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
    if (!indices) embree_failed(device_, "allocating geometry");
    for (size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) indices[3 * i + k] = mesh.triangles[i][k];
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(scene_, geometry, unsigned(m));
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(scene_);
  if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) embree_failed(device_, "building the scene");
}

RayTracer::~RayTracer() {
  rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
}

bool RayTracer::intersect(glm::vec3 o, glm::vec3 d, Hit& hit, float t_max, float time) const {
  if (!traceable(o, d, t_max)) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = t_max;
  rh.ray.time = time;
  rh.ray.mask = ~0u;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit = {rh.ray.tfar, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v};
  return true;
}

bool RayTracer::occluded(glm::vec3 o, glm::vec3 d, float t_max, float time) const {
  if (!traceable(o, d, t_max)) return true;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray{};
  ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
  ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
  ray.tnear = 0.0f;
  ray.tfar = t_max;
  ray.time = time;
  ray.mask = ~0u;
  rtcOccluded1(scene_, &context, &ray);
  return ray.tfar < 0.0f;  // Embree marks an occluded ray with tfar = -inf
}

bool traceable(glm::vec3 origin, glm::vec3 direction, float t_max) {
  // Embree's own test (Ray::valid), whose failure Debian's build turns into an abort.
  constexpr float embree_large = 1.844e18f;
  auto small = [](glm::vec3 v) {
    return std::abs(v.x) <= embree_large && std::abs(v.y) <= embree_large && std::abs(v.z) <= embree_large;
  };
  return small(origin) && small(direction) && !std::isnan(t_max);
}

float vertex_magnitude(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2) {
  glm::vec3 m = glm::max(glm::max(glm::abs(p0), glm::abs(p1)), glm::abs(p2));
  return glm::max(glm::max(m.x, m.y), m.z);
}

glm::vec3 offset_ray_origin(glm::vec3 p, glm::vec3 ng, glm::vec3 d, float magnitude) {
  const glm::vec3 n = glm::dot(ng, d) < 0 ? -ng : ng;
  return p + n * (magnitude * ray_offset_scale + ray_offset_floor);
}

}  // namespace pmj
