// glTF 2.0's metallic-roughness BRDF, as the specification's appendix B defines it, with
// KHR_materials_specular's factors on the dielectric's specular layer:
//
//   f = (1 - metallic) [(1 - F_d) base / pi + F_d D V] + metallic F_m D V
//   F_d = f0 + (f90 - f0) (1 - v.h)^5,  f0 = min(0.04 specular colour, 1) specular,  f90 = specular
//   F_m = base + (1 - base) (1 - v.h)^5
//
// D is GGX (Trowbridge-Reitz) with alpha = roughness^2 and V Smith's height-correlated
// visibility (the masking-shadowing term over 4 |n.l| |n.v|). Directions are sampled from a
// mixture: the specular lobe by its visible normals (Heitz 2018, "Sampling the GGX
// Distribution of Visible Normals"), the diffuse one by the cosine, the lobe picked by the
// BSDF point's own x, rescaled afterwards (as a light's triangle is), so that no other
// dimension is spent and the point keeps its strata. The mixture's density is what MIS
// weighs.
//
// These are the scalar formulas; the scattering kernel (scatter.cpp) computes the same,
// operation for operation, a vector of vertices at a time.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/glm.hpp>

#include "render/warps.h"
#include "samplers/point.h"

namespace pmj {

// GGX's alpha is at least this (roughness 0.03): a near mirror that still has a density,
// which light sampling and MIS need.
constexpr float min_alpha = 1e-3f;

// The BRDF at a vertex: its material's factors times its textures.
struct SurfaceBsdf {
  glm::vec3 base{0.0f};
  float metallic = 0, alpha = 1;
  glm::vec3 f0{0.0f};  // the dielectric layer's Fresnel at normal incidence
  float f90 = 0;       // and at grazing incidence
};

// The dielectric's Fresnel at normal incidence for its index of refraction (KHR_materials_ior;
// glTF's default 1.5 gives 0.04), from air; 0, the extension's infinite index, gives 1.
inline float dielectric_f0(float ior) {
  const float r = (ior - 1.0f) / (ior + 1.0f);
  return r * r;
}

inline SurfaceBsdf surface_bsdf(glm::vec3 base, float metallic, float roughness, float specular,
                                glm::vec3 specular_colour, float ior = 1.5f) {
  return {base, metallic, std::max(roughness * roughness, min_alpha),
          glm::min(dielectric_f0(ior) * specular_colour, glm::vec3(1.0f)) * specular, specular};
}

// A vertex whose BRDF is zero ends its path.
inline bool reflects(const SurfaceBsdf& b) {
  return b.base != glm::vec3(0.0f) || (b.metallic < 1 && b.f90 > 0);
}

inline float pow5(float x) {
  const float x2 = x * x;
  return x2 * x2 * x;
}

// The cosines a BRDF value needs: of the normal with wo, wi and their half vector h, of wo
// with h.
struct BsdfCosines {
  float nv, nl, nh, vh;
};
inline BsdfCosines bsdf_cosines(glm::vec3 n, glm::vec3 wo, glm::vec3 wi) {
  const glm::vec3 sum = wo + wi;
  const glm::vec3 h = sum / std::sqrt(glm::dot(sum, sum));
  return {glm::dot(n, wo), glm::dot(n, wi), glm::dot(n, h), glm::dot(wo, h)};
}

// The BRDF's value and the mixture's density (by solid angle) for the cosines c, with
// n.v and n.l > 0; `specular_probability` is the specular lobe's share of the mixture.
struct BsdfValue {
  glm::vec3 f;
  float pdf;
};
inline BsdfValue evaluate_bsdf(const SurfaceBsdf& b, float specular_probability, BsdfCosines c) {
  constexpr float inv_pi = std::numbers::inv_pi_v<float>, pi = std::numbers::pi_v<float>;
  const float a2 = b.alpha * b.alpha, one_minus_a2 = 1.0f - a2;
  const float t = c.nh * c.nh * one_minus_a2;
  const float denominator = 1.0f - t;  // nh^2 (a2 - 1) + 1
  const float d = a2 / (pi * denominator * denominator);
  const float lv = std::sqrt(c.nv * c.nv * one_minus_a2 + a2), ll = std::sqrt(c.nl * c.nl * one_minus_a2 + a2);
  const float specular = d * (0.5f / (c.nl * lv + c.nv * ll));
  const float q5 = pow5(1.0f - c.vh);
  const glm::vec3 fd = b.f0 + (glm::vec3(b.f90) - b.f0) * q5;
  const glm::vec3 fm = b.base + (glm::vec3(1.0f) - b.base) * q5;
  const glm::vec3 dielectric = (glm::vec3(1.0f) - fd) * (b.base * inv_pi) + fd * specular;
  const glm::vec3 f = (1.0f - b.metallic) * dielectric + b.metallic * (fm * specular);
  // The visible normals' density, D G1(v) / (4 n.v), with G1(v) = 2 n.v / (n.v + lv).
  const float specular_pdf = d * (0.5f / (c.nv + lv));
  const float pdf = (1.0f - specular_probability) * (c.nl * inv_pi) + specular_probability * specular_pdf;
  return {f, pdf};
}

// The specular lobe's share of the mixture at n.v: its Fresnel-weighted part of the
// reflected energy, estimated at normal-to-view incidence. 0 for a Lambertian surface.
inline float specular_probability(const SurfaceBsdf& b, float nv) {
  const float q5 = pow5(1.0f - std::clamp(nv, 0.0f, 1.0f));
  const glm::vec3 fd = b.f0 + (glm::vec3(b.f90) - b.f0) * q5;
  const glm::vec3 fm = b.base + (glm::vec3(1.0f) - b.base) * q5;
  auto mean = [](glm::vec3 v) { return (v.x + v.y + v.z) / 3.0f; };
  const float specular = (1.0f - b.metallic) * mean(fd) + b.metallic * mean(fm);
  const float diffuse = (1.0f - b.metallic) * mean((glm::vec3(1.0f) - fd) * b.base);
  const float total = specular + diffuse;
  return total > 0 ? specular / total : 0.0f;
}

// A visible normal of GGX (alpha) for the local direction wo (z > 0), from u.
inline glm::vec3 sample_visible_normal(float alpha, glm::vec3 wo, Point2 u) {
  const glm::vec3 v = glm::normalize(glm::vec3(alpha * wo.x, alpha * wo.y, wo.z));
  const float length2 = v.x * v.x + v.y * v.y;
  const glm::vec3 t1 = length2 > 0 ? glm::vec3(-v.y, v.x, 0.0f) / std::sqrt(length2) : glm::vec3(1, 0, 0);
  const glm::vec3 t2 = glm::cross(v, t1);
  const float r = std::sqrt(u.x), phi = 2.0f * std::numbers::pi_v<float> * u.y;
  const float p1 = r * std::cos(phi), s = 0.5f * (1.0f + v.z);
  const float p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * (r * std::sin(phi));
  const glm::vec3 n = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * v;
  return glm::normalize(glm::vec3(alpha * n.x, alpha * n.y, std::max(0.0f, n.z)));
}

// A direction about +z for the local wo, from the BSDF point u: the lobe by u.x, which is
// then rescaled over the lobe's share.
inline glm::vec3 sample_bsdf(const SurfaceBsdf& b, float specular_probability, glm::vec3 wo, Point2 u) {
  constexpr float below_one = 0x1.fffffep-1f;
  if (u.x < specular_probability) {
    const glm::vec3 m = sample_visible_normal(b.alpha, wo, {std::min(u.x / specular_probability, below_one), u.y});
    return 2.0f * glm::dot(wo, m) * m - wo;
  }
  u.x = std::min((u.x - specular_probability) / (1.0f - specular_probability), below_one);
  return cosine_hemisphere(u);
}

}  // namespace pmj
