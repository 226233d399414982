#include "render/texture.h"

#include <cmath>

namespace pmj {

namespace {

// The texel index for integer coordinate i under a wrap mode.
int wrap_index(int i, int n, Wrap mode) {
  switch (mode) {
    case Wrap::clamp: return i < 0 ? 0 : (i >= n ? n - 1 : i);
    case Wrap::mirror: {
      int period = 2 * n, k = ((i % period) + period) % period;
      return k < n ? k : period - 1 - k;
    }
    case Wrap::repeat: break;
  }
  return ((i % n) + n) % n;
}

// Bilinear between the four values of `values` (one per texel) around uv.
template <class Value>
Value bilinear(const std::vector<Value>& values, int width, int height, Wrap wrap_s, Wrap wrap_t, glm::vec2 uv) {
  float x = uv.x * float(width) - 0.5f, y = uv.y * float(height) - 0.5f;
  if (!std::isfinite(x) || !std::isfinite(y)) return values.front();
  float fx = std::floor(x), fy = std::floor(y);
  // Coordinates far outside the texture: reduce first so that the ints below cannot overflow.
  if (std::abs(fx) > 1e8f || std::abs(fy) > 1e8f) return values.front();
  int x0 = int(fx), y0 = int(fy);
  float tx = x - fx, ty = y - fy;
  auto at = [&](int i, int j) {
    return values[size_t(wrap_index(j, height, wrap_t)) * width + wrap_index(i, width, wrap_s)];
  };
  return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x0 + 1, y0)) +
         ty * ((1 - tx) * at(x0, y0 + 1) + tx * at(x0 + 1, y0 + 1));
}

}  // namespace

glm::vec3 Texture::lookup(glm::vec2 uv) const { return bilinear(texels, width, height, wrap_s, wrap_t, uv); }

float Texture::alpha_lookup(glm::vec2 uv) const {
  return alpha.empty() ? 1.0f : bilinear(alpha, width, height, wrap_s, wrap_t, uv);
}

glm::vec3 Texture::average() const {
  glm::dvec3 sum(0.0);
  for (const auto& t : texels) sum += glm::dvec3(t);
  return glm::vec3(sum / double(texels.size()));
}

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

}  // namespace pmj
