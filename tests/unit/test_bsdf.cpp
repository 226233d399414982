// The metallic-roughness BRDF (render/bsdf.h) as pbrt-v4 and Mitsuba 3 test theirs: the
// sampled directions against the mixture's density by a chi-square test, for a grid of
// roughness, metallic and incidence angles; reciprocity; energy (a white furnace of rough
// metal never exceeds 1, and its importance-sampled albedo matches a quadrature of f cos);
// and the Lambertian limit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "render/bsdf.h"
#include "samplers/bits.h"
#include "samplers/hash.h"

namespace pmj {
namespace {

constexpr double pi = std::numbers::pi;

float uniform(SplitMix64& rng) { return to_unit_float(rng.next_u32()); }

// A local direction (z up) at polar angle theta, azimuth phi.
glm::vec3 direction(double theta, double phi) {
  return glm::vec3(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                   float(std::cos(theta)));
}

// f and the mixture's density for local wo, wi (zero below the surface).
BsdfValue value(const SurfaceBsdf& b, float ps, glm::vec3 wo, glm::vec3 wi) {
  if (!(wi.z > 0 && wo.z > 0)) return {glm::vec3(0.0f), 0.0f};
  return evaluate_bsdf(b, ps, bsdf_cosines({0, 0, 1}, wo, wi));
}

// The integral of g(cos theta, phi) over the cell [z0, z1] x [phi0, phi1], where d omega =
// d(cos theta) d phi: the midpoint rule, its cells split in four until splitting changes the
// result by less than `tolerance` or `relative` of it (sharp lobes need a dozen levels where
// a diffuse one needs one or two).
template <class G>
double cell_integral(const G& g, double z0, double z1, double phi0, double phi1, double tolerance, double relative,
                     int depth = 0) {
  const double zm = 0.5 * (z0 + z1), pm = 0.5 * (phi0 + phi1), area = (z1 - z0) * (phi1 - phi0);
  const double coarse = g(zm, pm) * area;
  const double fine = 0.25 * area *
                      (g(0.5 * (z0 + zm), 0.5 * (phi0 + pm)) + g(0.5 * (zm + z1), 0.5 * (phi0 + pm)) +
                       g(0.5 * (z0 + zm), 0.5 * (pm + phi1)) + g(0.5 * (zm + z1), 0.5 * (pm + phi1)));
  if (std::abs(fine - coarse) < std::max(tolerance, relative * std::abs(fine)) || depth >= 12) return fine;
  return cell_integral(g, z0, zm, phi0, pm, tolerance / 4, relative, depth + 1) +
         cell_integral(g, zm, z1, phi0, pm, tolerance / 4, relative, depth + 1) +
         cell_integral(g, z0, zm, pm, phi1, tolerance / 4, relative, depth + 1) +
         cell_integral(g, zm, z1, pm, phi1, tolerance / 4, relative, depth + 1);
}

struct Case {
  float roughness, metallic, theta;
  std::string name() const {
    return "roughness " + std::to_string(roughness) + ", metallic " + std::to_string(metallic) + ", theta " +
           std::to_string(theta);
  }
};

std::vector<Case> grid() {
  std::vector<Case> cases;
  // Below roughness 0.2 (alpha 0.04) a lobe is narrower than the bins and the integration
  // resolve; the formulas are the same at every alpha.
  for (float roughness : {0.2f, 0.4f, 0.7f, 1.0f})
    for (float metallic : {0.0f, 0.5f, 1.0f})
      for (float theta : {0.0f, 0.8f, 1.45f}) cases.push_back({roughness, metallic, theta});
  return cases;
}

SurfaceBsdf material(const Case& c) {
  return surface_bsdf(glm::vec3(0.8f, 0.5f, 0.2f), c.metallic, c.roughness, 1.0f, glm::vec3(1.0f));
}

// 2^20 directions sampled for each case, binned by cos(theta) and phi over the upper
// hemisphere (directions below it, which the specular lobe's reflection can give, form one
// more bin), against the counts the density predicts, integrated over each bin adaptively.
// Bins expecting fewer than 5 are pooled. The threshold is
// the chi-square distribution's upper 1e-5 quantile, near dof + 4.3 sqrt(2 dof): over the
// 36 cases a false alarm in 2800 runs.
TEST(MetallicRoughness, SampledDirectionsFollowTheDensity) {
  constexpr int cos_bins = 16, phi_bins = 32;
  constexpr int n = 1 << 20;
  for (const Case& c : grid()) {
    const SurfaceBsdf b = material(c);
    const glm::vec3 wo = direction(c.theta, 0.3);
    const float ps = specular_probability(b, wo.z);
    std::vector<double> observed(cos_bins * phi_bins + 1, 0.0), expected(cos_bins * phi_bins + 1, 0.0);
    SplitMix64 rng(uint64_t(c.roughness * 100) * 31 + uint64_t(c.metallic * 10) * 7 + uint64_t(c.theta * 100));
    for (int k = 0; k < n; ++k) {
      const glm::vec3 wi = sample_bsdf(b, ps, wo, {uniform(rng), uniform(rng)});
      if (!(wi.z > 0)) {
        observed.back() += 1;
        continue;
      }
      const int i = std::min(int(wi.z * cos_bins), cos_bins - 1);
      double phi = std::atan2(double(wi.y), double(wi.x));
      if (phi < 0) phi += 2 * pi;
      const int j = std::min(int(phi / (2 * pi) * phi_bins), phi_bins - 1);
      observed[i * phi_bins + j] += 1;
    }
    auto density = [&](double z, double phi) { return double(value(b, ps, wo, direction(std::acos(z), phi)).pdf); };
    double above = 0;
    for (int i = 0; i < cos_bins; ++i)
      for (int j = 0; j < phi_bins; ++j) {
        // To half a sample, or a thousandth of the count.
        expected[i * phi_bins + j] = n * cell_integral(density, double(i) / cos_bins, double(i + 1) / cos_bins,
                                                       2 * pi * j / phi_bins, 2 * pi * (j + 1) / phi_bins, 0.5 / n, 1e-3);
        above += expected[i * phi_bins + j];
      }
    expected.back() = std::max(0.0, n - above);
    double chi2 = 0, pooled_expected = 0, pooled_observed = 0;
    int bins = 0;
    for (size_t k = 0; k < expected.size(); ++k) {
      if (expected[k] < 5) {
        pooled_expected += expected[k], pooled_observed += observed[k];
        continue;
      }
      chi2 += (observed[k] - expected[k]) * (observed[k] - expected[k]) / expected[k];
      ++bins;
    }
    if (pooled_expected >= 5) {
      chi2 += (pooled_observed - pooled_expected) * (pooled_observed - pooled_expected) / pooled_expected;
      ++bins;
    }
    const double dof = bins - 1;
    EXPECT_LT(chi2, dof + 4.3 * std::sqrt(2 * dof)) << c.name() << ": " << bins << " bins";
  }
}

TEST(MetallicRoughness, IsReciprocal) {
  SplitMix64 rng(3);
  for (const Case& c : grid()) {
    const SurfaceBsdf b = material(c);
    for (int k = 0; k < 200; ++k) {
      const glm::vec3 a = direction(std::acos(uniform(rng)), 2 * pi * uniform(rng));
      const glm::vec3 d = direction(std::acos(uniform(rng)), 2 * pi * uniform(rng));
      const glm::vec3 forward = value(b, 0.5f, a, d).f, backward = value(b, 0.5f, d, a).f;
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(forward[ch], backward[ch], 1e-5f * std::max(1.0f, forward[ch])) << c.name();
    }
  }
}

// A white metal reflects at most what arrives (single scattering under Smith's masking loses
// some at high roughness): its albedo, the mean of f cos / pdf over sampled directions, stays
// below 1 within four standard errors, and matches an adaptive quadrature of f cos.
TEST(MetallicRoughness, WhiteFurnaceOfRoughMetal) {
  constexpr int n = 1 << 16;
  for (float roughness : {0.2f, 0.4f, 0.7f, 1.0f})
    for (float theta : {0.0f, 0.8f, 1.45f}) {
      const SurfaceBsdf b = surface_bsdf(glm::vec3(1.0f), 1.0f, roughness, 1.0f, glm::vec3(1.0f));
      const glm::vec3 wo = direction(theta, 1.0);
      const float ps = specular_probability(b, wo.z);
      ASSERT_EQ(ps, 1.0f);
      SplitMix64 rng(uint64_t(roughness * 1000 + theta * 10));
      double sum = 0, sum2 = 0;
      for (int k = 0; k < n; ++k) {
        const glm::vec3 wi = sample_bsdf(b, ps, wo, {uniform(rng), uniform(rng)});
        const BsdfValue v = value(b, ps, wo, wi);
        const double w = v.pdf > 0 ? v.f.x * wi.z / v.pdf : 0.0;
        sum += w, sum2 += w * w;
      }
      const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
      auto reflected = [&](double z, double phi) { return value(b, ps, wo, direction(std::acos(z), phi)).f.x * z; };
      double quadrature = 0;
      for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 32; ++j)
          quadrature += cell_integral(reflected, i / 16.0, (i + 1) / 16.0, 2 * pi * j / 32, 2 * pi * (j + 1) / 32, 1e-7, 1e-4);
      const std::string name = "roughness " + std::to_string(roughness) + ", theta " + std::to_string(theta);
      EXPECT_LE(mean, 1.0 + 4 * se) << name;
      EXPECT_NEAR(mean, quadrature, 4 * se + 1e-3 * quadrature) << name << ", standard error " << se;
    }
}

// Without a specular layer and without metal, the BRDF is Lambertian exactly, and its
// mixture samples the cosine alone.
TEST(MetallicRoughness, LambertianLimit) {
  const SurfaceBsdf b = surface_bsdf(glm::vec3(0.6f, 0.4f, 0.2f), 0.0f, 0.5f, 0.0f, glm::vec3(1.0f));
  const glm::vec3 wo = direction(0.7, 0.2), wi = direction(0.4, 2.0);
  EXPECT_EQ(specular_probability(b, wo.z), 0.0f);
  const BsdfValue v = value(b, 0.0f, wo, wi);
  EXPECT_EQ(v.f, glm::vec3(0.6f, 0.4f, 0.2f) * std::numbers::inv_pi_v<float>);
  EXPECT_EQ(v.pdf, wi.z * std::numbers::inv_pi_v<float>);
  EXPECT_EQ(sample_bsdf(b, 0.0f, wo, {0.3f, 0.7f}), cosine_hemisphere({0.3f, 0.7f}));
}

}  // namespace
}  // namespace pmj
