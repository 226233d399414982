#include "render/environment_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include <OpenImageIO/hash.h>

#include "render/gltf_file.h"
#include "render/gltf_scene.h"
#include "render/image_decoding.h"

namespace pmj {

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

}  // namespace

Environment read_environment_file(const std::string& path, float rotate_degrees, float scale) {
  const std::string ext = lower_extension(path);
  if (ext != ".exr" && ext != ".hdr")
    throw SceneError(path + ": an environment map is an EXR or Radiance HDR file (.exr, .hdr): 8-bit images hold "
                            "display values, not radiance");
  std::vector<unsigned char> bytes;
  if (std::string error = read_file_bytes(path, bytes); !error.empty()) throw SceneError(path + ": " + error);
  DecodedImage image;
  if (std::string error = decode_image_with_oiio(bytes, path, image); !error.empty())
    throw SceneError(path + ": cannot be decoded (" + clipped(error, 300) + ")");
  Environment e;
  e.width = image.width, e.height = image.height;
  e.rotation = rotate_degrees * (std::numbers::pi_v<float> / 180.0f);
  e.texels.resize(size_t(e.width) * size_t(e.height));
  const bool grey = image.channels < 3;
  for (size_t i = 0; i < e.texels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const float v = image.values[i * size_t(image.channels) + size_t(grey ? 0 : c)];
      if (!std::isfinite(v) || v < 0)
        throw SceneError(path + ": texel (" + std::to_string(i % size_t(e.width)) + ", " +
                         std::to_string(i / size_t(e.width)) + ") channel " + std::to_string(c) + " is " + number(v) +
                         ": radiance is finite and non-negative");
      e.texels[i][c] = v * scale;
      if (!std::isfinite(e.texels[i][c]))
        throw SceneError(path + ": texel (" + std::to_string(i % size_t(e.width)) + ", " +
                         std::to_string(i / size_t(e.width)) + ") times --env-scale is not finite in single precision");
    }
  OIIO::SHA1 hash(bytes.data(), bytes.size());
  e.description = "map " + std::filesystem::path(path).filename().string() + " sha1 " + hash.digest() + " rotate " +
                  number(rotate_degrees) + " scale " + number(scale);
  return e;
}

Environment constant_environment(glm::vec3 radiance, const std::string& description) {
  Environment e;
  e.texels = {radiance};
  e.description = description;
  return e;
}

}  // namespace pmj
