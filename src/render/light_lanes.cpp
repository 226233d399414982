// Highway compiles this file once per instruction set, as it does scatter.cpp. The lanes are
// as many as a vector holds doubles (8 with AVX-512), the solid angle's bound being computed
// in double precision as Lights::sample computes it; the floats of the same lanes fill half
// a vector. Each operation is the scalar code's, in its order, and nothing is contracted
// into fused operations: tests/unit/test_light_lanes.cpp compares the two.
#include "render/light_lanes.h"

#include "render/lights.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/light_lanes.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "render/lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace pmj {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using DD = hn::ScalableTag<double>;
using DF = hn::Rebind<float, DD>;
using DI = hn::Rebind<int32_t, DD>;
using DI64 = hn::Rebind<int64_t, DD>;
using VF = hn::Vec<DF>;
using VD = hn::Vec<DD>;

using F3 = Vec3<VF>;
using D3 = Vec3<VD>;

HWY_INLINE D3 promote(DD dd, const F3& v) {
  return {hn::PromoteTo(dd, v.x), hn::PromoteTo(dd, v.y), hn::PromoteTo(dd, v.z)};
}

// A mask of double lanes as one of the float lanes they stand beside, through a value each
// represents exactly; and back.
HWY_INLINE hn::Mask<DF> as_float_mask(DD dd, DF df, hn::Mask<DD> m) {
  return hn::Gt(hn::DemoteTo(df, hn::IfThenElseZero(m, hn::Set(dd, 1.0))), hn::Zero(df));
}
HWY_INLINE hn::Mask<DD> as_double_mask(DD dd, DI di, hn::Mask<DI> m) {
  return hn::Gt(hn::PromoteTo(dd, hn::IfThenElseZero(m, hn::Set(di, 1))), hn::Zero(dd));
}

void SampleEmitters(const EmitterTable& table, ScatterLanes& l, size_t n) {
  const DD dd;
  const DF df;
  const DI di;
  const size_t lanes = hn::Lanes(dd);
  const size_t emitters = table.taken.size(), sources = table.source_cdf.size();
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  const auto none = hn::Set(di, -1);
  const Column<DD> source_cdf(dd, table.source_cdf.data(), 1, sources);
  const Column<DD> emitter_cdf(dd, table.emitter_cdf.data(), 1, emitters);
  const Column<DI> source_first(di, table.source_first.data(), 1, sources);
  const Column<DI> source_end(di, table.source_end.data(), 1, sources);
  const Column<DI> taken_column(di, table.taken.data(), 1, emitters);
  auto float_column = [&](int32_t field) {
    return Column<DF>(df, table.floats.data() + field, EmitterTable::float_fields, emitters);
  };
  auto double_column = [&](int32_t field) {
    return Column<DD>(dd, table.doubles.data() + field, EmitterTable::double_fields, emitters);
  };
  struct Column3 {
    Column<DF> x, y, z;
  };
  auto float_column3 = [&](int32_t field) {
    return Column3{float_column(field), float_column(field + 1), float_column(field + 2)};
  };
  const Column3 p0_column = float_column3(EmitterTable::p0), edge1_column = float_column3(EmitterTable::edge1),
                edge2_column = float_column3(EmitterTable::edge2), normal_column = float_column3(EmitterTable::normal),
                emission_column = float_column3(EmitterTable::emission);
  const Column<DF> area_column = float_column(EmitterTable::area);
  const Column<DF> probability_column = float_column(EmitterTable::probability);
  const Column<DD> centroid_x = double_column(EmitterTable::centroid);
  const Column<DD> centroid_y = double_column(EmitterTable::centroid + 1);
  const Column<DD> centroid_z = double_column(EmitterTable::centroid + 2);
  const Column<DD> radius_column = double_column(EmitterTable::radius);
  auto fetch3 = [&](const Column3& c, hn::Vec<DI> row) { return F3{c.x(df, row), c.y(df, row), c.z(df, row)}; };

  for (size_t k = 0; k < n; k += lanes) {
    // The choices: find_interval over the sources, then over the chosen mesh's emitters (the
    // halvings of each lane as many as its own; lanes done halve no more).
    VF choice, ux, uy;
    hn::LoadInterleaved2(df, &l.choices[k].x, choice, uy);
    hn::LoadInterleaved2(df, &l.light_point[k].x, ux, uy);
    auto find = [&](const Column<DD>& cdf, hn::Vec<DI> base, hn::Vec<DI> count, VD u) {
      for (auto more = hn::Gt(count, hn::Set(di, 1)); !hn::AllFalse(di, more); more = hn::Gt(count, hn::Set(di, 1))) {
        const auto half = hn::ShiftRight<1>(count), middle = hn::Add(base, half);
        const auto below = hn::RebindMask(di, as_float_mask(dd, df, hn::Le(cdf(dd, middle), u)));
        base = hn::IfThenElse(hn::And(more, below), middle, base);
        count = hn::IfThenElse(more, hn::Sub(count, half), count);
      }
      const auto below = hn::RebindMask(di, as_float_mask(dd, df, hn::Le(cdf(dd, base), u)));
      return hn::IfThenElse(below, hn::Add(base, hn::Set(di, 1)), base);
    };
    const auto last_source = hn::Set(di, int32_t(sources) - 1);
    const auto source =
        hn::Min(find(source_cdf, hn::Zero(di), hn::Set(di, int32_t(sources)), hn::PromoteTo(dd, choice)), last_source);
    const auto first = source_first(di, source), end = source_end(di, source);
    const auto mesh = hn::Gt(first, none);
    // Lanes of no mesh search emitter 0's one-entry range, and are marked below.
    const auto from_emitter = hn::IfThenElseZero(mesh, first);
    const auto count = hn::IfThenElse(mesh, hn::Sub(end, first), hn::Set(di, 1));
    const VD u = hn::PromoteTo(dd, ux);
    const auto last = hn::Sub(hn::Add(from_emitter, count), hn::Set(di, 1));
    const auto index = hn::Min(find(emitter_cdf, from_emitter, count, u), last);
    // rescaled (lights.cpp): u over the emitter's interval of the cdf, below 1.
    const auto previous = hn::Gt(index, from_emitter);
    const VD low = hn::IfThenElseZero(as_double_mask(dd, di, previous),
                                      emitter_cdf(dd, hn::Max(hn::Sub(index, hn::Set(di, 1)), hn::Zero(di))));
    const VD high = emitter_cdf(dd, index);
    const VF r = hn::DemoteTo(df, hn::Div(hn::Sub(u, low), hn::Sub(high, low)));
    const VF below_one = hn::Set(df, 0x1.fffffep-1f);
    const VF rescaled = hn::IfThenElse(hn::Lt(below_one, r), below_one, r);
    const auto taken = hn::And(mesh, hn::Ne(taken_column(di, index), hn::Zero(di)));
    hn::StoreU(hn::IfThenElse(taken, index, none), di, &l.light_emitter[k]);
    ux = hn::IfThenElse(hn::RebindMask(df, taken), rescaled, ux);
    hn::StoreInterleaved2(ux, uy, df, &l.light_point[k].x);
    F3 from;
    hn::LoadInterleaved3(df, &l.p[k].x, from.x, from.y, from.z);
    const F3 normal = fetch3(normal_column, index);
    const VF area = area_column(df, index);

    // subtended's bound (lights.cpp): where it holds, the triangle is sampled by area.
    const D3 origin = promote(dd, from);
    const D3 to_centroid{hn::Sub(centroid_x(dd, index), origin.x), hn::Sub(centroid_y(dd, index), origin.y),
                         hn::Sub(centroid_z(dd, index), origin.z)};
    const VD h = hn::Abs(dot(to_centroid, promote(dd, normal)));
    const VD off_centre = hn::Sub(hn::Sqrt(dot(to_centroid, to_centroid)), radius_column(dd, index));
    const VD nearest = hn::IfThenElse(hn::Lt(off_centre, h), h, off_centre);
    const VD bound = hn::Mul(hn::Mul(hn::Mul(hn::Set(dd, 0.99 * min_spherical_area), nearest), nearest), nearest);
    const auto by_area_d = hn::And(hn::Gt(nearest, hn::Zero(dd)), hn::Lt(hn::Mul(hn::PromoteTo(dd, area), h), bound));
    const auto by_area = hn::And(hn::RebindMask(df, taken), as_float_mask(dd, df, by_area_d));

    // The point uniform by area (warps.h's uniform_triangle) and its density by solid angle.
    const auto fold = hn::Gt(hn::Add(ux, uy), one);
    const VF bx = hn::IfThenElse(fold, hn::Sub(one, ux), ux), by = hn::IfThenElse(fold, hn::Sub(one, uy), uy);
    const F3 p0 = fetch3(p0_column, index), edge1 = fetch3(edge1_column, index), edge2 = fetch3(edge2_column, index);
    const F3 position{hn::Add(hn::Add(p0.x, hn::Mul(bx, edge1.x)), hn::Mul(by, edge2.x)),
                      hn::Add(hn::Add(p0.y, hn::Mul(bx, edge1.y)), hn::Mul(by, edge2.y)),
                      hn::Add(hn::Add(p0.z, hn::Mul(bx, edge1.z)), hn::Mul(by, edge2.z))};
    const VF pdf_area = hn::Div(probability_column(df, index), area);
    const F3 to_light{hn::Sub(position.x, from.x), hn::Sub(position.y, from.y), hn::Sub(position.z, from.z)};
    const VF distance2 = dot(to_light, to_light);
    const VF inverse = hn::Div(one, hn::Sqrt(distance2));
    const F3 wi{hn::Mul(to_light.x, inverse), hn::Mul(to_light.y, inverse), hn::Mul(to_light.z, inverse)};
    const VF cos_light = hn::Neg(dot(normal, wi));
    const auto lit = hn::Gt(cos_light, zero);  // only the front face emits
    const F3 emission = fetch3(emission_column, index);

    hn::StoreInterleaved3(wi.x, wi.y, wi.z, df, &l.light_wi[k].x);
    hn::StoreInterleaved3(position.x, position.y, position.z, df, &l.light_position[k].x);
    hn::StoreInterleaved3(hn::IfThenElseZero(lit, emission.x), hn::IfThenElseZero(lit, emission.y),
                          hn::IfThenElseZero(lit, emission.z), df, &l.light_radiance[k].x);
    hn::StoreU(hn::IfThenElseZero(lit, hn::Div(hn::Mul(pdf_area, distance2), cos_light)), df, &l.light_pdf[k]);
    hn::StoreU(hn::Zero(di), di, &l.light_delta[k]);
    hn::StoreU(hn::Zero(di), di, &l.light_infinite[k]);
    hn::StoreU(hn::VecFromMask(di, hn::RebindMask(di, hn::Not(by_area))), di, &l.light_scalar[k]);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace pmj
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace pmj {

HWY_EXPORT(SampleEmitters);

void sample_emitters(const EmitterTable& table, ScatterLanes& lanes, size_t n) {
  if (table.floats.empty()) {  // nothing to gather from: every lane is the scalar code's
    for (size_t k = 0; k < n; ++k) lanes.light_emitter[k] = lanes.light_scalar[k] = -1;
    return;
  }
  HWY_DYNAMIC_DISPATCH(SampleEmitters)(table, lanes, n);
}

}  // namespace pmj
#endif  // HWY_ONCE
