// What the renderer's vector kernels (scatter.cpp, hit_lanes.cpp, light_lanes.cpp) share,
// compiled into each instruction set's namespace: 3-vectors of lanes with glm's arithmetic
// in glm's order, and the columns of a table read at a vector of rows. Included once per
// instruction set, after hwy/highway.h, behind Highway's per-target include guard.
#if defined(PMJ_RENDER_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PMJ_RENDER_LANES_INL_H_
#undef PMJ_RENDER_LANES_INL_H_
#else
#define PMJ_RENDER_LANES_INL_H_
#endif

#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace pmj {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// A glm::vec3 per lane.
template <class V>
struct Vec3 {
  V x, y, z;
};

template <class D>
HWY_INLINE Vec3<hn::Vec<D>> load3(D d, const glm::vec3* p) {
  Vec3<hn::Vec<D>> v;
  hn::LoadInterleaved3(d, &p->x, v.x, v.y, v.z);
  return v;
}
template <class D, class V>
HWY_INLINE void store3(D d, const Vec3<V>& v, glm::vec3* p) {
  hn::StoreInterleaved3(v.x, v.y, v.z, d, &p->x);
}

template <class V>
HWY_INLINE Vec3<V> operator+(const Vec3<V>& a, const Vec3<V>& b) {
  return {hn::Add(a.x, b.x), hn::Add(a.y, b.y), hn::Add(a.z, b.z)};
}
template <class V>
HWY_INLINE Vec3<V> operator-(const Vec3<V>& a, const Vec3<V>& b) {
  return {hn::Sub(a.x, b.x), hn::Sub(a.y, b.y), hn::Sub(a.z, b.z)};
}
template <class V>
HWY_INLINE Vec3<V> operator*(const Vec3<V>& a, const Vec3<V>& b) {
  return {hn::Mul(a.x, b.x), hn::Mul(a.y, b.y), hn::Mul(a.z, b.z)};
}
template <class V>
HWY_INLINE Vec3<V> operator*(const Vec3<V>& a, V s) {
  return {hn::Mul(a.x, s), hn::Mul(a.y, s), hn::Mul(a.z, s)};
}
template <class V>
HWY_INLINE Vec3<V> operator*(V s, const Vec3<V>& a) {
  return {hn::Mul(s, a.x), hn::Mul(s, a.y), hn::Mul(s, a.z)};
}
template <class V>
HWY_INLINE Vec3<V> operator/(const Vec3<V>& a, V s) {
  return {hn::Div(a.x, s), hn::Div(a.y, s), hn::Div(a.z, s)};
}
template <class V, class M>
HWY_INLINE Vec3<V> select(M m, const Vec3<V>& a, const Vec3<V>& b) {
  return {hn::IfThenElse(m, a.x, b.x), hn::IfThenElse(m, a.y, b.y), hn::IfThenElse(m, a.z, b.z)};
}
// glm's dot: (x x' + y y') + z z'.
template <class V>
HWY_INLINE V dot(const Vec3<V>& a, const Vec3<V>& b) {
  return hn::Add(hn::Add(hn::Mul(a.x, b.x), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z));
}
template <class V>
HWY_INLINE Vec3<V> negate(const Vec3<V>& a) {
  return {hn::Neg(a.x), hn::Neg(a.y), hn::Neg(a.z)};
}

// A column of a table, read at a vector of rows (int32 lanes, as many as D has): held in a
// vector and permuted where the table has no more rows than the vector has lanes (a scene's
// few lights or meshes: one instruction where a gather loads every lane), else gathered.
// Row r is data[r * stride].
template <class D>
class Column {
 public:
  using T = hn::TFromD<D>;
  using DI = hn::Rebind<int32_t, D>;
  Column(D d, const T* data, int32_t stride, size_t rows) : data_(data), stride_(stride), held_(rows <= hn::Lanes(d)) {
    HWY_ALIGN T entries[hn::MaxLanes(d)] = {};
    if (held_)
      for (size_t r = 0; r < rows; ++r) entries[r] = data[r * size_t(stride)];
    vector_ = hn::Load(d, entries);
  }
  hn::Vec<D> operator()(D d, hn::Vec<DI> row) const {
    if constexpr (sizeof(T) == 8) {
      const hn::Rebind<int64_t, D> wide;
      if (held_) return hn::TableLookupLanes(vector_, hn::IndicesFromVec(d, hn::PromoteTo(wide, row)));
      return hn::GatherIndex(d, data_, hn::PromoteTo(wide, hn::Mul(row, hn::Set(DI(), stride_))));
    } else {
      const hn::RebindToSigned<D> index;
      if (held_) return hn::TableLookupLanes(vector_, hn::IndicesFromVec(d, hn::BitCast(index, row)));
      return hn::GatherIndex(d, data_, hn::BitCast(index, hn::Mul(row, hn::Set(DI(), stride_))));
    }
  }

 private:
  const T* data_;
  int32_t stride_;
  bool held_;
  hn::Vec<D> vector_;
};

}  // namespace HWY_NAMESPACE
}  // namespace pmj
HWY_AFTER_NAMESPACE();

#endif  // PMJ_RENDER_LANES_INL_H_
