#include "render/environment_light.h"

#include <cmath>
#include <numbers>
#include <vector>

namespace pmj {

namespace {

constexpr double pi = std::numbers::pi;

// Each texel's luminance times the sine at its row's centre: proportional to the power it
// sends, since a texel's solid angle is 2 pi^2 sin(theta) / (width height).
std::vector<float> texel_weights(const Environment& e) {
  std::vector<float> weights(e.texels.size());
  for (int row = 0; row < e.height; ++row) {
    const double sin_theta = std::sin(pi * (row + 0.5) / e.height);
    for (int column = 0; column < e.width; ++column) {
      const size_t i = size_t(row) * size_t(e.width) + size_t(column);
      weights[i] = float(luminance(e.texels[i]) * sin_theta);
    }
  }
  return weights;
}

}  // namespace

EnvironmentLight::EnvironmentLight(const Environment& environment) : environment_(environment) {
  if (environment.constant()) {
    luminance_integral_ = 4 * pi * luminance(environment.texels[0]);
    return;
  }
  const std::vector<float> weights = texel_weights(environment);
  if (environment.importance_sampled) distribution_.emplace(weights, size_t(environment.width), size_t(environment.height));
  double sum = 0;
  for (float w : weights) sum += w;
  luminance_integral_ = sum * 2 * pi * pi / (double(environment.width) * environment.height);
}

EnvironmentLight::Sample EnvironmentLight::sample(Point2 u) const {
  if (!distribution_) {
    const float y = 1.0f - 2.0f * u.y, r = std::sqrt(std::max(0.0f, 1.0f - y * y));
    const float phi = 2.0f * std::numbers::pi_v<float> * u.x;
    const glm::vec3 direction(r * std::cos(phi), y, r * std::sin(phi));
    return {direction, environment_.radiance(direction), float(1 / (4 * pi))};
  }
  float pdf_uv;
  const Point2 uv = distribution_->sample(u, pdf_uv);
  float sin_theta;
  const glm::vec3 direction = environment_direction({uv.x, uv.y}, environment_.rotation, sin_theta);
  // The density and radiance are those of the direction's own texel, as pdf() and a path
  // that meets the environment see them.
  return {direction, environment_.radiance(direction), pdf(direction)};
}

float EnvironmentLight::pdf(glm::vec3 direction) const {
  if (!distribution_) return float(1 / (4 * pi));
  const glm::vec2 uv = environment_uv(direction, environment_.rotation);
  const float sin_theta = std::sqrt(std::max(0.0f, 1.0f - direction.y * direction.y));
  if (!(sin_theta > 0)) return 0.0f;
  return distribution_->pdf({uv.x, uv.y}) / (2.0f * std::numbers::pi_v<float> * std::numbers::pi_v<float> * sin_theta);
}

}  // namespace pmj
