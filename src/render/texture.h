// Image textures: linear RGB texels (and alpha, where the image has any below 1), bilinear
// lookup with glTF's wrap modes.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace pmj {

enum class Wrap { repeat, clamp, mirror };

struct Texture {
  std::string name;  // for messages
  int width = 0, height = 0;
  std::vector<glm::vec3> texels;  // linear RGB, row 0 at v = 0 (the top of the image)
  std::vector<float> alpha;       // in [0, 1], as texels; empty: 1 everywhere
  Wrap wrap_s = Wrap::repeat, wrap_t = Wrap::repeat;

  // Bilinear between the four texels around uv, texel centres at (i + 1/2) / width.
  glm::vec3 lookup(glm::vec2 uv) const;
  float alpha_lookup(glm::vec2 uv) const;
  glm::vec3 average() const;
};

// The sRGB transfer function's inverse (IEC 61966-2-1), for colour textures.
float srgb_to_linear(float encoded);

}  // namespace pmj
