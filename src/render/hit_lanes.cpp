// Highway compiles this file once per instruction set, as it does scatter.cpp. Each operation
// is the scalar code's, in its order (glm's normalize is v times 1 / sqrt(dot(v, v))), and
// nothing is contracted into fused operations: tests/unit/test_hit_lanes.cpp compares them.
#include "render/hit_lanes.h"

#include <cstddef>

#include "render/scatter.h"
#include "render/scene.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/hit_lanes.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "render/lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace pmj {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<D>;
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;

using V3 = Vec3<V>;

// (1 - u - v) a + u b + v c, as glm evaluates it.
HWY_INLINE V3 interpolate(V w, V u, V v, const V3& a, const V3& b, const V3& c) {
  return {hn::Add(hn::Add(hn::Mul(w, a.x), hn::Mul(u, b.x)), hn::Mul(v, c.x)),
          hn::Add(hn::Add(hn::Mul(w, a.y), hn::Mul(u, b.y)), hn::Mul(v, c.y)),
          hn::Add(hn::Add(hn::Mul(w, a.z), hn::Mul(u, b.z)), hn::Mul(v, c.z))};
}

void HitVertices(const SurfaceTable& t, std::span<const Hit> hits, std::span<const Ray> rays, HitLanes& out) {
  const D d;
  const DI di;
  const size_t lanes = hn::Lanes(d), n = hits.size();
  // The hits' and rays' fields read in place, gathered by their offsets in floats.
  constexpr int32_t hit_stride = sizeof(Hit) / sizeof(float), ray_stride = sizeof(Ray) / sizeof(float);
  static_assert(sizeof(Hit) % sizeof(float) == 0 && sizeof(Ray) % sizeof(float) == 0);
  static_assert(offsetof(Hit, t) == 0 && offsetof(Hit, mesh) == 4 && offsetof(Hit, triangle) == 8 &&
                offsetof(Hit, u) == 12 && offsetof(Hit, v) == 16 && offsetof(Ray, direction) == 12);
  const float* hit_floats = &hits.data()->t;
  const int32_t* hit_ints = reinterpret_cast<const int32_t*>(hits.data());  // mesh, triangle: 1, 2
  const float* directions = &rays.data()->direction.x;
  const float* faces = &t.faces.data()->normal.x;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const VI none = hn::Set(di, -1);
  const size_t meshes = t.taken.size();
  const Column<DI> taken_column(di, t.taken.data(), 1, meshes), base_column(di, t.triangle_base.data(), 1, meshes);
  const Column<DI> smooth_column(di, t.smooth.data(), 1, meshes);
  const Column<D> albedo_x(d, t.albedo.data(), 3, meshes), albedo_y(d, t.albedo.data() + 1, 3, meshes),
      albedo_z(d, t.albedo.data() + 2, 3, meshes);
  for (size_t k = 0; k < n; k += lanes) {
    // Lanes past the last hit read hit 0, and are marked scalar.
    const auto in_batch = hn::FirstN(di, n - k);
    const VI entry = hn::IfThenElseZero(in_batch, hn::Iota(di, int32_t(k)));
    const VI hit_index = hn::Mul(entry, hn::Set(di, hit_stride));
    const VI mesh = hn::GatherIndex(di, hit_ints + 1, hit_index);
    const auto found = hn::And(in_batch, hn::Ne(mesh, none));
    const VI safe_mesh = hn::IfThenElseZero(found, mesh);
    const auto taken = hn::And(found, hn::Ne(taken_column(di, safe_mesh), hn::Zero(di)));
    const VI triangle =
        hn::IfThenElseZero(taken, hn::Add(base_column(di, safe_mesh), hn::GatherIndex(di, hit_ints + 2, hit_index)));
    const auto mask = hn::RebindMask(d, taken);
    const V u = hn::GatherIndex(d, hit_floats + 3, hit_index), v = hn::GatherIndex(d, hit_floats + 4, hit_index);
    const VI ray_index = hn::Mul(entry, hn::Set(di, ray_stride));
    const V3 direction{hn::GatherIndex(d, directions, ray_index), hn::GatherIndex(d, directions + 1, ray_index),
                       hn::GatherIndex(d, directions + 2, ray_index)};

    // path_vertex (path_vertex.h).
    const VI face_index = hn::ShiftLeft<2>(triangle);
    const V3 normal{hn::GatherIndex(d, faces, face_index), hn::GatherIndex(d, faces + 1, face_index),
                    hn::GatherIndex(d, faces + 2, face_index)};
    const V magnitude = hn::GatherIndex(d, faces + 3, face_index);
    const VI corner_index = hn::Mul(triangle, hn::Set(di, 3));
    VI corner[3];
    for (int c = 0; c < 3; ++c)
      corner[c] = hn::Mul(hn::GatherIndex(di, t.corners.data() + c, corner_index), hn::Set(di, 3));
    auto at = [&](const float* table, int c) {
      return V3{hn::GatherIndex(d, table, corner[c]), hn::GatherIndex(d, table + 1, corner[c]),
                hn::GatherIndex(d, table + 2, corner[c])};
    };
    const V w = hn::Sub(hn::Sub(one, u), v);
    const V3 p = interpolate(w, u, v, at(t.positions.data(), 0), at(t.positions.data(), 1), at(t.positions.data(), 2));
    const V cos_out = hn::Neg(dot(normal, direction));
    const V3 facing = select(hn::Gt(cos_out, zero), normal, negate(normal));

    // shading_normal (shading_normal.h), without a normal map.
    const V3 m = interpolate(w, u, v, at(t.normals.data(), 0), at(t.normals.data(), 1), at(t.normals.data(), 2));
    const V length2 = dot(m, m), inverse = hn::Div(one, hn::Sqrt(length2));
    const auto smooth = hn::RebindMask(d, hn::Ne(smooth_column(di, safe_mesh), hn::Zero(di)));
    const V3 n = select(hn::And(smooth, hn::Gt(length2, zero)),
                        V3{hn::Mul(m.x, inverse), hn::Mul(m.y, inverse), hn::Mul(m.z, inverse)}, normal);
    const V3 shading = select(hn::Lt(dot(n, facing), zero), negate(n), n);

    const V3 albedo{albedo_x(d, safe_mesh), albedo_y(d, safe_mesh), albedo_z(d, safe_mesh)};

    store3(d, p, &out.p[k]);
    store3(d, normal, &out.ng[k]);
    store3(d, facing, &out.facing[k]);
    store3(d, shading, &out.shading_normal[k]);
    store3(d, albedo, &out.albedo[k]);
    hn::StoreU(cos_out, d, &out.cos_out[k]);
    hn::StoreU(magnitude, d, &out.magnitude[k]);
    hn::StoreU(hn::VecFromMask(di, hn::RebindMask(di, hn::Not(mask))), di, &out.scalar[k]);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace pmj
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace pmj {

HWY_EXPORT(HitVertices);

SurfaceTable::SurfaceTable(const Scene& scene) {
  int32_t vertices = 0;
  for (const Mesh& mesh : scene.meshes) {
    const Material& material = scene.materials[mesh.material];
    const bool normal_map = material.normal_texture.texture >= 0 && !mesh.tangents.empty();
    triangle_base.push_back(int32_t(faces.size()));
    taken.push_back(!mesh.moving() && !normal_map ? -1 : 0);
    smooth.push_back(mesh.normals.empty() ? 0 : -1);
    albedo.insert(albedo.end(), {material.albedo.x, material.albedo.y, material.albedo.z});
    for (const glm::uvec3 c : mesh.triangles) {
      corners.insert(corners.end(), {vertices + int32_t(c.x), vertices + int32_t(c.y), vertices + int32_t(c.z)});
      faces.push_back(face_of(mesh.positions[c.x], mesh.positions[c.y], mesh.positions[c.z]));
    }
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      const glm::vec3 p = mesh.positions[i], n = mesh.normals.empty() ? glm::vec3(0.0f) : mesh.normals[i];
      positions.insert(positions.end(), {p.x, p.y, p.z});
      normals.insert(normals.end(), {n.x, n.y, n.z});
    }
    vertices += int32_t(mesh.positions.size());
  }
}

void hit_vertices(const SurfaceTable& table, std::span<const Hit> hits, std::span<const Ray> rays, HitLanes& lanes) {
  const size_t n = hits.size(), padded = (n + lane_padding - 1) / lane_padding * lane_padding;
  if (lanes.scalar.size() < padded) {  // they grow and never shrink
    for (auto* v : {&lanes.p, &lanes.ng, &lanes.facing, &lanes.shading_normal, &lanes.albedo}) v->resize(padded);
    lanes.cos_out.resize(padded), lanes.magnitude.resize(padded), lanes.scalar.resize(padded);
  }
  if (table.faces.empty()) {  // no triangle to gather from, and so no hit
    for (size_t k = 0; k < n; ++k) lanes.scalar[k] = -1;
    return;
  }
  if (n > 0) HWY_DYNAMIC_DISPATCH(HitVertices)(table, hits, rays, lanes);
}

}  // namespace pmj
#endif  // HWY_ONCE
