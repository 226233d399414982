#include "render/ray_tracer.h"

#include "render/hit_lanes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pmj {

namespace {

[[noreturn]] void embree_failed(RTCDevice device, const char* what) {
  throw std::runtime_error(std::string("Embree: ") + what + " failed (error " +
                           std::to_string(int(rtcGetDeviceError(device))) + ")");
}

// Embree's packet types and calls by width.
template <int N>
struct Packet;
template <>
struct Packet<4> {
  using RayHit = RTCRayHit4;
  using Ray = RTCRay4;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect4(valid, s, c, r); }
  static void occluded(const int* valid, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded4(valid, s, c, r); }
};
template <>
struct Packet<8> {
  using RayHit = RTCRayHit8;
  using Ray = RTCRay8;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect8(valid, s, c, r); }
  static void occluded(const int* valid, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded8(valid, s, c, r); }
};
template <>
struct Packet<16> {
  using RayHit = RTCRayHit16;
  using Ray = RTCRay16;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect16(valid, s, c, r); }
  static void occluded(const int* valid, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded16(valid, s, c, r); }
};

// The ray ID Embree passes to filter functions for camera rays.
constexpr unsigned camera_ray_id = 1;

// Lane i of a packet's rays from `ray`; an untraceable ray's lane is left out (valid 0).
template <class PacketRay>
int fill_lane(PacketRay& packet, int i, const Ray& ray) {
  packet.org_x[i] = ray.origin.x, packet.org_y[i] = ray.origin.y, packet.org_z[i] = ray.origin.z;
  packet.dir_x[i] = ray.direction.x, packet.dir_y[i] = ray.direction.y, packet.dir_z[i] = ray.direction.z;
  packet.tnear[i] = 0.0f;
  packet.tfar[i] = ray.t_max;
  packet.time[i] = ray.time;
  packet.mask[i] = ~0u;
  packet.id[i] = ray.from_camera ? camera_ray_id : 0;
  packet.flags[i] = 0;
  return traceable(ray.origin, ray.direction, ray.t_max) ? -1 : 0;
}

constexpr Ray idle_lane{glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 1.0f), 0.0f, 0.0f};

// Embree calls this for each candidate hit on a mesh whose material filters hits, in packets
// of N lanes, for closest-hit and occlusion rays alike: a hit that is not there (in a cut-out,
// or on a back face of a single-sided surface seen by the camera) is turned down and the ray
// goes on. Embree's Ng is cross(v1 - v0, v2 - v0): the front face's side, counter-clockwise
// as in glTF.
void filter_hits(const RTCFilterFunctionNArguments* args) {
  const auto& [scene, mesh] = *static_cast<const SurfaceOf*>(args->geometryUserPtr);
  const Material& material = scene->materials[mesh->material];
  const unsigned n = args->N;
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    if (!material.double_sided && RTCRayN_id(args->ray, n, i) == camera_ray_id) {
      const glm::vec3 d(RTCRayN_dir_x(args->ray, n, i), RTCRayN_dir_y(args->ray, n, i), RTCRayN_dir_z(args->ray, n, i));
      const glm::vec3 ng(RTCHitN_Ng_x(args->hit, n, i), RTCHitN_Ng_y(args->hit, n, i), RTCHitN_Ng_z(args->hit, n, i));
      if (glm::dot(d, ng) > 0) {
        args->valid[i] = 0;
        continue;
      }
    }
    const glm::uvec3 tri = mesh->triangles[RTCHitN_primID(args->hit, n, i)];
    if (!surface_present(*scene, *mesh, tri, RTCHitN_u(args->hit, n, i), RTCHitN_v(args->hit, n, i)))
      args->valid[i] = 0;
  }
}

}  // namespace

std::string_view intersection_name(Intersection intersection) {
  switch (intersection) {
    case Intersection::watertight: return "watertight";
    case Intersection::fast: return "fast";
  }
  return {};
}

std::optional<Intersection> parse_intersection(std::string_view name) {
  for (Intersection i : all_intersections)
    if (intersection_name(i) == name) return i;
  return std::nullopt;
}

RayTracer::RayTracer(const Scene& scene, Intersection intersection) : surfaces_(std::make_unique<SurfaceTable>(scene)) {
  device_ = rtcNewDevice(nullptr);
  if (!device_) embree_failed(nullptr, "creating a device");
  if (rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) packet_width_ = 16;
  else if (rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) packet_width_ = 8;
  scene_ = rtcNewScene(device_);
  if (intersection == Intersection::watertight) rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  filtered_.reserve(scene.meshes.size());  // Embree keeps pointers into it
  faces_.resize(scene.meshes.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    if (!mesh.moving())
      faces_[m] = std::span(surfaces_->faces).subspan(surfaces_->triangle_base[m], mesh.triangles.size());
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
    if (scene.materials[mesh.material].filters_hits()) {
      filtered_.push_back({&scene, &mesh});
      rtcSetGeometryUserData(geometry, &filtered_.back());
      rtcSetGeometryIntersectFilterFunction(geometry, filter_hits);
      rtcSetGeometryOccludedFilterFunction(geometry, filter_hits);
    }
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

template <int N>
void RayTracer::intersect_packets(std::span<const Ray> rays, std::span<Hit> hits) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (size_t first = 0; first < rays.size(); first += N) {
    const int lanes = int(std::min<size_t>(N, rays.size() - first));
    typename Packet<N>::RayHit packet;
    alignas(4 * N) int valid[N];  // Embree loads the mask as one vector: aligned to its width
    for (int i = 0; i < N; ++i) {
      // Lanes past the last ray are filled too, so that Embree reads defined values there.
      const int v = fill_lane(packet.ray, i, i < lanes ? rays[first + i] : idle_lane);
      valid[i] = i < lanes ? v : 0;
      packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    }
    Packet<N>::intersect(valid, scene_, &context, &packet);
    for (int i = 0; i < lanes; ++i) {
      Hit& hit = hits[first + i];
      if (!valid[i] || packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
        hit.mesh = Hit::no_hit;
        continue;
      }
      hit = {packet.ray.tfar[i], packet.hit.geomID[i], packet.hit.primID[i], packet.hit.u[i], packet.hit.v[i]};
    }
  }
}

template <int N>
void RayTracer::occluded_packets(std::span<const Ray> rays, std::span<uint8_t> blocked) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (size_t first = 0; first < rays.size(); first += N) {
    const int lanes = int(std::min<size_t>(N, rays.size() - first));
    typename Packet<N>::Ray packet;
    alignas(4 * N) int valid[N];  // Embree loads the mask as one vector: aligned to its width
    for (int i = 0; i < N; ++i) {
      const int v = fill_lane(packet, i, i < lanes ? rays[first + i] : idle_lane);
      valid[i] = i < lanes ? v : 0;
    }
    Packet<N>::occluded(valid, scene_, &context, &packet);
    // Embree marks an occluded ray with tfar = -inf; an untraceable ray counts as occluded.
    for (int i = 0; i < lanes; ++i) blocked[first + i] = !valid[i] || packet.tfar[i] < 0.0f;
  }
}

void RayTracer::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
  switch (packet_width_) {
    case 16: return intersect_packets<16>(rays, hits);
    case 8: return intersect_packets<8>(rays, hits);
    default: return intersect_packets<4>(rays, hits);
  }
}

void RayTracer::occluded(std::span<const Ray> rays, std::span<uint8_t> blocked) const {
  switch (packet_width_) {
    case 16: return occluded_packets<16>(rays, blocked);
    case 8: return occluded_packets<8>(rays, blocked);
    default: return occluded_packets<4>(rays, blocked);
  }
}

bool traceable(glm::vec3 origin, glm::vec3 direction, float t_max) {
  // Embree's own test (Ray::valid), whose failure Debian's build turns into an abort.
  constexpr float embree_large = 1.844e18f;
  auto small = [](glm::vec3 v) {
    return std::abs(v.x) <= embree_large && std::abs(v.y) <= embree_large && std::abs(v.z) <= embree_large;
  };
  return small(origin) && small(direction) && !std::isnan(t_max);
}


}  // namespace pmj
