#include "bench/lane_wavefront.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "bench/timing.h"
#include "render/camera_rays.h"

namespace pmj {

// Checked at run time, before any code compiled for them runs.
bool lane_wavefront_supported() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }

// Everything below is compiled for AVX2 and FMA, and reached only through the check above.
// Apart from the two entry points it lives in an anonymous namespace, so that no other file
// links to a copy built for them.
#pragma GCC push_options
#pragma GCC target("avx2,fma")

namespace {

// ---- eight lanes as GCC vector extensions ----

constexpr int lanes = 8;
using F = float __attribute__((vector_size(32)));
using I = int32_t __attribute__((vector_size(32)));  // masks: -1 true, 0 false
using U = uint32_t __attribute__((vector_size(32)));

F splat(float v) { return F{} + v; }
U bits(F v) {
  U r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}
F from_bits(U v) {
  F r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}
F select(I mask, F a, F b) { return mask ? a : b; }
F max(F a, F b) { return a > b ? a : b; }
F abs(F v) { return from_bits(bits(v) & 0x7fffffffu); }
F negate_where(I mask, F v) { return from_bits(bits(v) ^ (U(mask) & 0x80000000u)); }
F sqrt(F v) { return __builtin_ia32_sqrtps256(v); }

struct V3 {
  F x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(F s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
V3 operator*(V3 a, V3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
F dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 negate_where(I mask, V3 v) { return {negate_where(mask, v.x), negate_where(mask, v.y), negate_where(mask, v.z)}; }
V3 normalize(V3 v) { return (1.0f / sqrt(dot(v, v))) * v; }
void set_lane(V3& v, int k, glm::vec3 value) { v.x[k] = value.x, v.y[k] = value.y, v.z[k] = value.z; }
glm::vec3 lane(const V3& v, int k) { return {v.x[k], v.y[k], v.z[k]}; }

// sin and cos on [-pi/4, pi/4]: Cephes' single-precision polynomials.
void sincos_quarter(F x, F& s, F& c) {
  const F z = x * x;
  s = x + x * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
  c = 1.0f - 0.5f * z + z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
}

// A cosine-distributed direction about unit n: the concentric map lifted to the hemisphere
// (warps.h), in Duff et al.'s frame.
V3 cosine_about(V3 n, F ux, F uy) {
  const F a = 2.0f * ux - 1.0f, b = 2.0f * uy - 1.0f;
  const I wide = abs(a) > abs(b);
  const F r = select(wide, a, b), across = select(wide, b, a);
  F s, c;
  sincos_quarter(std::numbers::pi_v<float> / 4 * (across / select(r == 0.0f, splat(1.0f), r)), s, c);
  // Past the diagonal the angle is pi/2 less the ratio's: sine and cosine swap.
  const F dx = r * select(wide, c, s), dy = r * select(wide, s, c);
  const F dz = sqrt(max(splat(0.0f), 1.0f - dx * dx - dy * dy));
  const F sign = from_bits((bits(n.z) & 0x80000000u) | bits(splat(1.0f)));
  const F p = -1.0f / (sign + n.z), q = n.x * n.y * p;
  const V3 tangent{1.0f + sign * n.x * n.x * p, sign * q, -sign * n.x}, bitangent{q, sign + n.y * n.y * p, -n.y};
  return dx * tangent + dy * bitangent + dz * n;
}

// Counter-based uniform numbers, for one path (uint32_t) or eight (U): Wellons' lowbias32
// hash of the path's key and a counter, the top 24 bits kept as bits.h keeps them.
template <class T>
T lowbias32(T x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  return x ^ (x >> 16);
}
float uniform(uint32_t key, uint32_t counter) { return float(lowbias32(key + counter * 0x9e3779b9u) >> 8) * 0x1p-24f; }
F uniform(U key, uint32_t counter) {
  return __builtin_convertvector(I(lowbias32(key + counter * 0x9e3779b9u) >> 8), F) * 0x1p-24f;
}

// ---- the wavefront ----

// Rays as arrays, one per coordinate, each with its path and what the path carries along it:
// the throughput for a closest-hit ray, the contribution if unblocked for a shadow ray.
struct RayArrays {
  std::vector<float> ox, oy, oz, dx, dy, dz, t_max, r, g, b;
  std::vector<int> path;
  size_t size = 0;
  explicit RayArrays(size_t capacity) {
    for (auto* v : {&ox, &oy, &oz, &dx, &dy, &dz, &t_max, &r, &g, &b}) v->resize(capacity);
    path.resize(capacity);
  }
  void push(glm::vec3 o, glm::vec3 d, float t, glm::vec3 carried, int p) {
    const size_t n = size++;
    ox[n] = o.x, oy[n] = o.y, oz[n] = o.z, dx[n] = d.x, dy[n] = d.y, dz[n] = d.z, t_max[n] = t;
    r[n] = carried.x, g[n] = carried.y, b[n] = carried.z, path[n] = p;
  }
  glm::vec3 carried(size_t n) const { return {r[n], g[n], b[n]}; }
};

// Rays first..first+7 into a packet; lanes past the end are invalid.
template <class Packet>
void fill_packet(const RayArrays& rays, size_t first, Packet& ray, int* valid) {
  for (int k = 0; k < lanes; ++k) {
    const bool live = first + size_t(k) < rays.size;
    const size_t i = live ? first + size_t(k) : first;
    valid[k] = live ? -1 : 0;
    ray.org_x[k] = rays.ox[i], ray.org_y[k] = rays.oy[i], ray.org_z[k] = rays.oz[i];
    ray.dir_x[k] = rays.dx[i], ray.dir_y[k] = rays.dy[i], ray.dir_z[k] = rays.dz[i];
    ray.tnear[k] = 0.0f, ray.tfar[k] = rays.t_max[i], ray.time[k] = 0.0f, ray.mask[k] = ~0u, ray.flags[k] = 0;
  }
}

// What shading reads of eight hits and their light points, gathered lane by lane.
struct Gathered {
  I hit{};
  V3 p0{}, p1{}, p2{}, albedo{}, direction{}, throughput{};
  F u{}, v{};
  U key{};
  V3 light_p0{}, light_edge1{}, light_edge2{}, light_normal{}, emission{};
  F light_density{}, light_u{};
};

class LaneWavefront {
 public:
  LaneWavefront(const SceneView& view, int width, int height, int segments, int batch)
      : view_(view), width_(width), height_(height), segments_(segments), batch_(batch),
        rays_(size_t(batch)), next_(size_t(batch)), shadows_(size_t(batch)) {}

  LaneWavefrontImage render(uint32_t seed) {
    LaneWavefrontImage image;
    embree_seconds_ = 0;
    const int pixels = width_ * height_;
    for (int start = 0; start < pixels; start += batch_) {
      const int count = std::min(batch_, pixels - start);
      start_batch(seed, start, count);
      for (int segment = 1; rays_.size > 0; ++segment) {
        next_.size = shadows_.size = 0;
        for (size_t first = 0; first < rays_.size; first += lanes) shade(first, segment);
        trace_shadows();
        std::swap(rays_, next_);
      }
      for (const glm::vec3& l : radiance_) {
        image.sum += glm::dvec3(l);
        image.sum_squares += glm::dvec3(l) * glm::dvec3(l);
      }
    }
    image.embree_seconds = embree_seconds_;
    return image;
  }

 private:
  using clock = std::chrono::steady_clock;

  void start_batch(uint32_t seed, int start, int count) {
    rays_.size = 0;
    radiance_.assign(size_t(count), glm::vec3(0.0f));
    keys_.resize(size_t(count));
    const float aspect = float(width_) / float(height_);
    for (int k = 0; k < count; ++k) {
      const int pixel = start + k;
      const uint32_t key = lowbias32(seed * 0x9e3779b9u ^ uint32_t(pixel));
      keys_[size_t(k)] = key;
      const CameraRay r = camera_ray(view_.scene.camera, aspect, (float(pixel % width_) + uniform(key, 0)) / float(width_),
                                     (float(pixel / width_) + uniform(key, 1)) / float(height_), {0.5f, 0.5f});
      rays_.push(r.origin, r.direction, std::numeric_limits<float>::infinity(), glm::vec3(1.0f), k);
    }
  }

  Gathered trace_and_gather(size_t first, int segment) {
    alignas(32) RTCRayHit8 packet;
    alignas(32) int valid[lanes];
    fill_packet(rays_, first, packet.ray, valid);
    for (int k = 0; k < lanes; ++k) packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context = RayTracer::incoherent_context();
    const auto start = clock::now();
    rtcIntersect8(valid, view_.tracer.embree_scene(), &context, &packet);
    embree_seconds_ += std::chrono::duration<double>(clock::now() - start).count();

    Gathered g;
    const uint32_t counter = uint32_t(segment) * 8;
    for (int k = 0; k < lanes; ++k) {
      if (packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
      const size_t ray = first + size_t(k);
      const Mesh& mesh = view_.scene.meshes[packet.hit.geomID[k]];
      const Material& material = view_.scene.materials[mesh.material];
      const glm::uvec3 t = mesh.triangles[packet.hit.primID[k]];
      const glm::vec3 p0 = mesh.positions[t.x], p1 = mesh.positions[t.y], p2 = mesh.positions[t.z];
      const glm::vec3 direction(packet.ray.dir_x[k], packet.ray.dir_y[k], packet.ray.dir_z[k]);
      const int path = rays_.path[ray];
      // Emitters seen directly count; met by a bounce, they are next-event estimation's.
      if (segment == 1 && material.emissive() && glm::dot(glm::cross(p1 - p0, p2 - p0), direction) < 0)
        radiance_[size_t(path)] += material.emission;
      g.hit[k] = -1;
      set_lane(g.p0, k, p0), set_lane(g.p1, k, p1), set_lane(g.p2, k, p2);
      set_lane(g.albedo, k, material.albedo), set_lane(g.direction, k, direction);
      set_lane(g.throughput, k, rays_.carried(ray));
      g.u[k] = packet.hit.u[k], g.v[k] = packet.hit.v[k];
      g.key[k] = keys_[size_t(path)];
      // The emitter, chosen as Lights::sample chooses.
      float u = uniform(g.key[k], counter + 1);
      const Lights::Triangle light = view_.lights.triangle(view_.lights.choose(uniform(g.key[k], counter), u));
      g.light_u[k] = u;
      set_lane(g.light_p0, k, light.p0), set_lane(g.light_edge1, k, light.edge1);
      set_lane(g.light_edge2, k, light.edge2), set_lane(g.light_normal, k, light.normal);
      set_lane(g.emission, k, view_.scene.materials[view_.scene.meshes[light.mesh].material].emission);
      g.light_density[k] = light.area_density;
    }
    return g;
  }

  // Rays first..first+7: traced, shaded, and their shadow and bounce rays queued.
  void shade(size_t first, int segment) {
    const Gathered g = trace_and_gather(first, segment);
    const uint32_t counter = uint32_t(segment) * 8;
    const V3 ng = normalize(cross(g.p1 - g.p0, g.p2 - g.p0));
    const V3 p = (1.0f - g.u - g.v) * g.p0 + g.u * g.p1 + g.v * g.p2;
    const V3 facing = negate_where(dot(ng, g.direction) > 0.0f, ng);
    // offset_ray_origin's push off the surface, from the vertices' largest coordinate.
    const F magnitude = max(max(max(max(abs(g.p0.x), abs(g.p0.y)), max(abs(g.p0.z), abs(g.p1.x))),
                                max(max(abs(g.p1.y), abs(g.p1.z)), max(abs(g.p2.x), abs(g.p2.y)))),
                            abs(g.p2.z));
    const F offset = magnitude * ray_offset_scale + ray_offset_floor;
    const I reflects = g.hit & ((g.albedo.x != 0.0f) | (g.albedo.y != 0.0f) | (g.albedo.z != 0.0f));

    // The light point, uniform by area: the square folded along its diagonal (warps.h).
    const F lv = uniform(g.key, counter + 2);
    const I fold = g.light_u + lv > 1.0f;
    const F b1 = select(fold, 1.0f - g.light_u, g.light_u), b2 = select(fold, 1.0f - lv, lv);
    const V3 position = g.light_p0 + b1 * g.light_edge1 + b2 * g.light_edge2;
    const V3 to_light = position - p;
    const F distance2 = dot(to_light, to_light);
    const V3 wi = (1.0f / sqrt(distance2)) * to_light;
    const F cos_light = -dot(g.light_normal, wi), cos_surface = dot(facing, wi);
    const I lit = reflects & (cos_light > 0.0f) & (cos_surface > 0.0f);
    const V3 shadow_origin = p + offset * negate_where(dot(ng, wi) < 0.0f, ng);
    const V3 shadow = position - shadow_origin;
    const F length = sqrt(dot(shadow, shadow));
    const V3 shadow_direction = (1.0f / length) * shadow;
    const F weight = cos_surface * cos_light / (distance2 * g.light_density) * std::numbers::inv_pi_v<float>;
    const V3 contribution = weight * (g.throughput * g.albedo * g.emission);

    const bool bounces = segment + 1 < segments_;
    V3 bounce{}, bounce_origin{};
    if (bounces) {
      bounce = cosine_about(facing, uniform(g.key, counter + 3), uniform(g.key, counter + 4));
      bounce_origin = p + offset * negate_where(dot(ng, bounce) < 0.0f, ng);
    }
    const V3 next_throughput = g.throughput * g.albedo;
    for (int k = 0; k < lanes; ++k) {
      if (!reflects[k]) continue;
      const int path = rays_.path[first + size_t(k)];
      if (lit[k])
        shadows_.push(lane(shadow_origin, k), lane(shadow_direction, k), length[k] * (1.0f - shadow_ray_shortening),
                      lane(contribution, k), path);
      if (bounces)
        next_.push(lane(bounce_origin, k), lane(bounce, k), std::numeric_limits<float>::infinity(),
                   lane(next_throughput, k), path);
    }
  }

  void trace_shadows() {
    for (size_t first = 0; first < shadows_.size; first += lanes) {
      alignas(32) RTCRay8 packet;
      alignas(32) int valid[lanes];
      fill_packet(shadows_, first, packet, valid);
      RTCIntersectContext context = RayTracer::incoherent_context();
      const auto start = clock::now();
      rtcOccluded8(valid, view_.tracer.embree_scene(), &context, &packet);
      embree_seconds_ += std::chrono::duration<double>(clock::now() - start).count();
      for (size_t k = 0; k < size_t(lanes) && first + k < shadows_.size; ++k)
        if (packet.tfar[k] >= 0.0f) radiance_[size_t(shadows_.path[first + k])] += shadows_.carried(first + k);
    }
  }

  const SceneView& view_;
  const int width_, height_, segments_, batch_;
  RayArrays rays_, next_, shadows_;
  std::vector<glm::vec3> radiance_;
  std::vector<uint32_t> keys_;
  double embree_seconds_ = 0;
};

}  // namespace

LaneWavefrontImage render_lane_wavefront(const SceneView& view, int width, int height, int segments, int batch,
                                         uint32_t seed) {
  return std::make_unique<LaneWavefront>(view, width, height, segments, batch)->render(seed);
}

LaneWavefrontFigures measure_lane_wavefront(const SceneView& view, int width, int height, int segments, int batch,
                                            double seconds) {
  auto wavefront = std::make_unique<LaneWavefront>(view, width, height, segments, batch);
  glm::dvec3 total(0.0);
  uint32_t seed = 0;
  uint64_t paths = 0;
  double embree_seconds = 0, all_seconds = 0;
  LaneWavefrontFigures f;
  f.rate = best_rate(seconds, double(width) * height, [&] {
    const auto start = std::chrono::steady_clock::now();
    const LaneWavefrontImage image = wavefront->render(++seed);
    all_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    embree_seconds += image.embree_seconds;
    total += image.sum;
    paths += uint64_t(width) * uint64_t(height);
  });
  f.embree_fraction = embree_seconds / all_seconds;
  f.mean = total / double(paths);
  return f;
}

#pragma GCC pop_options

}  // namespace pmj
