// Loading glTF 2.0 scenes (.gltf with .bin or data URIs, and .glb) into a Scene.
#pragma once

#include <functional>
#include <optional>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/scene.h"

namespace pmj {

// A scene the renderer cannot use; the message names the file and the element.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An image decoded to floats in [0,1] as stored (no colour conversion), rows top first.
struct DecodedImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> values;  // width * height * channels
};

// Decodes an encoded image (PNG, JPEG, ...). `name` is the URI, or a name with an
// extension matching the MIME type for embedded images. Returns an error message, or ""
// on success. Kept out of the loader so that it does not depend on an image library.
using ImageDecoder = std::function<std::string(const std::vector<unsigned char>& encoded,
                                               const std::string& name, DecodedImage& image)>;

struct SceneLoadOptions {
  std::string camera;          // node or camera name; empty: the first camera in the scene
  ImageDecoder decode_image;   // empty: textures are reported and their factors used alone
  // The shutter interval in animation time (seconds); empty: the camera node's
  // extras.shutter = [open, close], or no motion (the scene at time 0).
  std::optional<std::pair<float, float>> shutter;
};

// Moving meshes are sampled at this many times over the shutter (linear in between).
constexpr int motion_steps = 16;

// Files the scene refers to are read only from its own folder: absolute paths, '..' and
// URIs other than relative files and data URIs are refused, and no path is ever expanded
// by a shell. Accessors are validated (bounds, overflow, index range, finite values)
// before any data is used. Features the renderer does not model are reported once each in
// `warnings`, naming the material or element and the feature. Node animations
// (translation, rotation, scale; linear and step interpolation) move meshes over the
// shutter.
Scene load_gltf_scene(const std::string& path, const SceneLoadOptions& options,
                      std::vector<std::string>& warnings);

}  // namespace pmj
