// Highway compiles this file once per instruction set (foreach_target.h re-includes it) and
// the code after HWY_ONCE picks the best the CPU runs. Each operation is the one its scalar
// formula does, in the same order (glm's dot is (x x' + y y') + z z', vector-by-scalar
// products are per component), and the build does not contract products and sums into fused
// ones, so that every instruction set gives every bit the same: tests/unit/
// test_scatter_kernel.cpp compares them with the scalar formulas.
#include "render/scatter.h"

#include <limits>
#include <numbers>

#include "render/ray_tracer.h"
#include "render/warps.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/scatter.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "render/lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace pmj {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;
using DI = hn::RebindToSigned<D>;

using V3 = Vec3<V>;

// offset_ray_origin (ray_tracer.h).
HWY_INLINE V3 offset_origin(D d, const V3& p, const V3& ng, const V3& dir, V magnitude) {
  const V3 n = select(hn::Lt(dot(ng, dir), hn::Zero(d)), negate(ng), ng);
  const V push = hn::Add(hn::Mul(magnitude, hn::Set(d, ray_offset_scale)), hn::Set(d, ray_offset_floor));
  return p + n * push;
}

// power_heuristic (integrator.h).
HWY_INLINE V power_heuristic(V a, V b) {
  const V a2 = hn::Mul(a, a);
  return hn::Div(a2, hn::Add(a2, hn::Mul(b, b)));
}

// Frame(n).to_world(v) (warps.h).
HWY_INLINE V3 to_world(D d, const V3& n, const V3& v) {
  const V one = hn::Set(d, 1.0f);
  const V sign = hn::CopySign(one, n.z);
  const V a = hn::Div(hn::Set(d, -1.0f), hn::Add(sign, n.z)), b = hn::Mul(hn::Mul(n.x, n.y), a);
  const V3 s{hn::Add(one, hn::Mul(hn::Mul(hn::Mul(sign, n.x), n.x), a)), hn::Mul(sign, b), hn::Neg(hn::Mul(sign, n.x))};
  const V3 t{b, hn::Add(sign, hn::Mul(hn::Mul(n.y, n.y), a)), hn::Neg(n.y)};
  return (v.x * s + v.y * t) + v.z * n;
}

// cosine_hemisphere (warps.h), with sin_cos_quarter's polynomials; both branches of the
// concentric map computed and the one that holds kept.
HWY_INLINE V3 cosine_hemisphere(D d, V ux, V uy) {
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f);
  const V a = hn::Sub(hn::Mul(two, ux), one), b = hn::Sub(hn::Mul(two, uy), one);
  const M a_major = hn::Gt(hn::Abs(a), hn::Abs(b));
  const V x = hn::Mul(hn::Set(d, std::numbers::pi_v<float> / 4), hn::IfThenElse(a_major, hn::Div(b, a), hn::Div(a, b)));
  const V z = hn::Mul(x, x);
  auto polynomial = [&](const float (&c)[3]) {
    return hn::Add(hn::Mul(hn::Add(hn::Mul(hn::Set(d, c[0]), z), hn::Set(d, c[1])), z), hn::Set(d, c[2]));
  };
  const V sin = hn::Add(x, hn::Mul(hn::Mul(x, z), polynomial(sin_coefficients)));
  const V cos =
      hn::Add(hn::Sub(one, hn::Mul(hn::Set(d, 0.5f), z)), hn::Mul(hn::Mul(z, z), polynomial(cos_coefficients)));
  const V radius = hn::IfThenElse(a_major, a, b);
  const M centre = hn::And(hn::Eq(a, zero), hn::Eq(b, zero));
  const V dx = hn::IfThenElse(centre, zero, hn::Mul(radius, hn::IfThenElse(a_major, cos, sin)));
  const V dy = hn::IfThenElse(centre, zero, hn::Mul(radius, hn::IfThenElse(a_major, sin, cos)));
  const V w = hn::Sub(hn::Sub(one, hn::Mul(dx, dx)), hn::Mul(dy, dy));
  return {dx, dy, hn::Sqrt(hn::IfThenElse(hn::Lt(zero, w), w, zero))};
}

// std::max({a, b, c}) and std::min / std::max of two, as the standard library defines them.
HWY_INLINE V largest(V a, V b, V c) {
  const V ab = hn::IfThenElse(hn::Lt(a, b), b, a);
  return hn::IfThenElse(hn::Lt(ab, c), c, ab);
}

// The metallic-roughness BRDF at a vector of vertices (bsdf.h's SurfaceBsdf, and the
// specular lobe's share of the sampling mixture).
struct Bsdf {
  V3 base, f0;
  V metallic, alpha, f90, specular_probability;
};

HWY_INLINE V pow5(V x) {
  const V x2 = hn::Mul(x, x);
  return hn::Mul(hn::Mul(x2, x2), x);
}

// bsdf_cosines (bsdf.h).
struct Cosines {
  V nv, nl, nh, vh;
};
HWY_INLINE Cosines cosines(const V3& n, const V3& wo, const V3& wi) {
  const V3 sum = wo + wi;
  const V3 h = sum / hn::Sqrt(dot(sum, sum));
  return {dot(n, wo), dot(n, wi), dot(n, h), dot(wo, h)};
}

// evaluate_bsdf (bsdf.h): the BRDF's value into f, the mixture's density into pdf.
HWY_INLINE void evaluate(D d, const Bsdf& b, const Cosines& c, V3& f, V& pdf) {
  const V one = hn::Set(d, 1.0f), half = hn::Set(d, 0.5f);
  const V pi = hn::Set(d, std::numbers::pi_v<float>), inv_pi = hn::Set(d, std::numbers::inv_pi_v<float>);
  const V3 ones{one, one, one}, f90{b.f90, b.f90, b.f90};
  const V a2 = hn::Mul(b.alpha, b.alpha), one_minus_a2 = hn::Sub(one, a2);
  const V denominator = hn::Sub(one, hn::Mul(hn::Mul(c.nh, c.nh), one_minus_a2));
  const V distribution = hn::Div(a2, hn::Mul(hn::Mul(pi, denominator), denominator));
  const V lv = hn::Sqrt(hn::Add(hn::Mul(hn::Mul(c.nv, c.nv), one_minus_a2), a2));
  const V ll = hn::Sqrt(hn::Add(hn::Mul(hn::Mul(c.nl, c.nl), one_minus_a2), a2));
  const V specular = hn::Mul(distribution, hn::Div(half, hn::Add(hn::Mul(c.nl, lv), hn::Mul(c.nv, ll))));
  const V q5 = pow5(hn::Sub(one, c.vh));
  const V3 fd = b.f0 + (f90 - b.f0) * q5;
  const V3 fm = b.base + (ones - b.base) * q5;
  const V3 dielectric = (ones - fd) * (b.base * inv_pi) + fd * specular;
  f = hn::Sub(one, b.metallic) * dielectric + b.metallic * (fm * specular);
  const V specular_pdf = hn::Mul(distribution, hn::Div(half, hn::Add(c.nv, lv)));
  pdf = hn::Add(hn::Mul(hn::Sub(one, b.specular_probability), hn::Mul(c.nl, inv_pi)),
                hn::Mul(b.specular_probability, specular_pdf));
}

void ScatterKernel(const ScatterSettings& settings, ScatterLanes& l, size_t n) {
  const D d;
  const DI di;
  const size_t lanes = hn::Lanes(d);
  const V zero = hn::Zero(d), inv_pi = hn::Set(d, std::numbers::inv_pi_v<float>);
  for (size_t k = 0; k < n; k += lanes) {
    const V3 p = load3(d, &l.p[k]), ng = load3(d, &l.ng[k]), facing = load3(d, &l.facing[k]);
    const V3 ns = load3(d, &l.shading_normal[k]), albedo = load3(d, &l.albedo[k]);
    const V3 throughput = load3(d, &l.throughput[k]);
    const V magnitude = hn::LoadU(d, &l.magnitude[k]);
    const V3 reflectance = albedo * inv_pi;
    Bsdf bsdf{};
    V3 wo{};
    if (settings.glossy) {
      bsdf = {albedo, load3(d, &l.f0[k]), hn::LoadU(d, &l.metallic[k]), hn::LoadU(d, &l.alpha[k]),
              hn::LoadU(d, &l.f90[k]), hn::LoadU(d, &l.specular_probability[k])};
      wo = load3(d, &l.wo[k]);
    }

    if (settings.samples_lights) {
      const V3 light_p = load3(d, &l.light_position[k]), wi = load3(d, &l.light_wi[k]);
      const V light_pdf = hn::LoadU(d, &l.light_pdf[k]);
      const M delta = hn::RebindMask(d, hn::Ne(hn::LoadU(di, &l.light_delta[k]), hn::Zero(di)));
      const M infinite = hn::RebindMask(d, hn::Ne(hn::LoadU(di, &l.light_infinite[k]), hn::Zero(di)));
      const V cos_surface = dot(ns, wi);
      M casts = hn::And(hn::And(hn::Gt(light_pdf, zero), hn::Gt(cos_surface, zero)), hn::Gt(dot(wi, facing), zero));
      V3 f = reflectance;
      V bsdf_pdf = hn::Mul(cos_surface, inv_pi);
      if (settings.glossy) {
        const Cosines c = cosines(ns, wo, wi);
        casts = hn::And(casts, hn::Gt(c.nv, zero));
        evaluate(d, bsdf, c, f, bsdf_pdf);
      }
      // shadow_ray (path_vertex.h), or toward a light at infinity, without end.
      const V3 origin = offset_origin(d, p, ng, wi, magnitude);
      const V3 shadow = light_p - origin;
      const V length = hn::Sqrt(dot(shadow, shadow));
      store3(d, origin, &l.shadow_origin[k]);
      store3(d, select(infinite, wi, shadow / length), &l.shadow_direction[k]);
      hn::StoreU(hn::IfThenElse(infinite, hn::Set(d, std::numeric_limits<float>::infinity()),
                                hn::Mul(length, hn::Set(d, 1.0f - shadow_ray_shortening))),
                 d, &l.shadow_t_max[k]);
      const V weight = settings.mis_weights ? hn::IfThenElse(delta, hn::Set(d, 1.0f), power_heuristic(light_pdf, bsdf_pdf))
                                            : hn::Set(d, 1.0f);
      const V3 contribution = ((((weight * throughput) * f) * cos_surface) * load3(d, &l.light_radiance[k])) / light_pdf;
      store3(d, contribution, &l.contribution[k]);
      hn::StoreU(hn::BitCast(di, hn::VecFromMask(d, casts)), di, &l.casts_shadow[k]);
    }
    if (!settings.samples_bsdf) continue;

    V3 local;
    if (settings.glossy) {
      local = load3(d, &l.local_direction[k]);
    } else {
      V ux, uy;
      hn::LoadInterleaved2(d, &l.bsdf_point[k].x, ux, uy);
      local = cosine_hemisphere(d, ux, uy);
    }
    const V3 wi = to_world(d, ns, local);
    const V cos_surface = dot(ns, wi);
    M goes_on = hn::And(hn::Not(hn::Le(dot(wi, facing), zero)), hn::Not(hn::Le(cos_surface, zero)));
    V3 next_throughput;
    V next_bsdf_pdf;
    if (settings.glossy) {
      const Cosines c = cosines(ns, wo, wi);
      V3 f;
      evaluate(d, bsdf, c, f, next_bsdf_pdf);
      goes_on = hn::And(goes_on, hn::And(hn::Gt(c.nv, zero), hn::Gt(next_bsdf_pdf, zero)));
      next_throughput = throughput * ((f * c.nl) / next_bsdf_pdf);
    } else {
      next_throughput = throughput * albedo;
      next_bsdf_pdf = hn::Mul(cos_surface, inv_pi);
    }
    if (settings.roulette) {
      V survive = largest(next_throughput.x, next_throughput.y, next_throughput.z);
      const V one = hn::Set(d, 1.0f), floor = hn::Set(d, 0.05f);
      survive = hn::IfThenElse(hn::Lt(survive, one), survive, one);
      survive = hn::IfThenElse(hn::Lt(survive, floor), floor, survive);
      V choice_x, choice_y;
      hn::LoadInterleaved2(d, &l.choices[k].x, choice_x, choice_y);
      goes_on = hn::And(goes_on, hn::Not(hn::Ge(choice_y, survive)));
      next_throughput = next_throughput / survive;
    }
    store3(d, next_throughput, &l.next_throughput[k]);
    hn::StoreU(next_bsdf_pdf, d, &l.next_bsdf_pdf[k]);
    store3(d, offset_origin(d, p, ng, wi, magnitude), &l.next_origin[k]);
    store3(d, wi, &l.next_direction[k]);
    hn::StoreU(hn::BitCast(di, hn::VecFromMask(d, goes_on)), di, &l.goes_on[k]);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace pmj
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace pmj {

HWY_EXPORT(ScatterKernel);

void ScatterLanes::make_room(size_t n) {
  const size_t padded = (n + lane_padding - 1) / lane_padding * lane_padding;
  if (p.size() >= padded) return;
  for (auto* v : {&p, &ng, &facing, &shading_normal, &albedo, &throughput, &wo, &f0, &light_wi, &light_position,
                  &light_radiance, &local_direction, &shadow_origin, &shadow_direction, &contribution, &next_origin,
                  &next_direction, &next_throughput})
    v->resize(padded);
  for (auto* v : {&magnitude, &metallic, &alpha, &f90, &specular_probability, &light_pdf, &time, &shadow_t_max,
                  &next_bsdf_pdf})
    v->resize(padded);
  bsdf_point.resize(padded), choices.resize(padded), light_point.resize(padded);
  for (auto* v : {&light_delta, &light_infinite, &light_emitter, &light_scalar, &casts_shadow, &goes_on})
    v->resize(padded);
}

void scatter(const ScatterSettings& settings, ScatterLanes& lanes, size_t n) {
  HWY_DYNAMIC_DISPATCH(ScatterKernel)(settings, lanes, n);
}

}  // namespace pmj
#endif  // HWY_ONCE
