#include "render/gltf_scene.h"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

namespace pmj {

namespace {

namespace fs = std::filesystem;

// The folder external files must come from, shared with tinygltf's callbacks.
struct FileAccess {
  fs::path folder;
  std::string scene_file;
  std::string refusal;  // why the last read was refused, for the error message
};

// A relative URI inside the scene's folder, or a reason to refuse it.
std::string check_relative_uri(const std::string& uri) {
  if (uri.find(':') != std::string::npos && uri.rfind("data:", 0) != 0)
    return "URI scheme not allowed (only relative files and data URIs): '" + uri + "'";
  fs::path p(uri);
  if (p.is_absolute() || (!uri.empty() && (uri[0] == '/' || uri[0] == '\\')))
    return "absolute path not allowed: '" + uri + "'";
  for (const auto& part : p)
    if (part == "..") return "'..' not allowed in '" + uri + "'";
  return {};
}

// tinygltf asks about "folder/uri"; the checks apply to the URI as written. Returns false,
// and records why, when the URI is refused.
bool allowed(const std::string& path, FileAccess& access) {
  if (path == access.scene_file) return true;
  std::string uri = path;
  std::string prefix = access.folder.string();
  if (!prefix.empty() && uri.rfind(prefix + "/", 0) == 0) uri = uri.substr(prefix.size() + 1);
  if (std::string reason = check_relative_uri(uri); !reason.empty()) {
    if (access.refusal.empty()) access.refusal = reason;
    return false;
  }
  return true;
}

bool file_exists(const std::string& path, void* user) {
  auto& access = *static_cast<FileAccess*>(user);
  std::error_code ec;
  return allowed(path, access) && fs::is_regular_file(path, ec);
}

// No shell expansion of any kind: the path is used as written.
std::string keep_path(const std::string& path, void*) { return path; }

bool read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto& access = *static_cast<FileAccess*>(user);
  if (!allowed(path, access)) {
    if (err) *err = access.refusal;
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (err) *err = "cannot read '" + path + "'";
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is not allowed";
  return false;
}

// Images are decoded by the renderer's decoder, not by tinygltf: keep the encoded bytes.
bool keep_image_undecoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                          const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

class Loader {
 public:
  Loader(const std::string& path, std::vector<std::string>& warnings)
      : path_(path), warnings_(warnings) {}

  Scene load(const SceneLoadOptions& options) {
    decode_image_ = options.decode_image;
    read_model();
    Scene scene;
    scene.source = path_;
    load_materials(scene);
    int scene_index = model_.defaultScene >= 0 ? model_.defaultScene : 0;
    if (model_.scenes.empty()) fail("the file has no scene");
    if (scene_index >= int(model_.scenes.size())) fail("scene " + std::to_string(scene_index) + " does not exist");
    load_animations();
    choose_shutter(options, scene);
    std::vector<glm::mat4> roots(step_times_.size(), glm::mat4(1.0f));
    for (int node : model_.scenes[scene_index].nodes) visit(node, roots, scene, options, 0);
    if (scene.meshes.empty()) fail("the scene has no triangles");
    compute_bounds(scene);
    bool has_light = false;
    for (const Mesh& m : scene.meshes) has_light = has_light || scene.materials[m.material].emissive();
    if (!has_light) fail("the scene has no emissive material on any triangle: nothing to light it");
    if (!camera_found_) {
      if (!options.camera.empty()) fail("no camera named '" + options.camera + "'");
      scene.camera = framing_camera(scene);
      warn("no camera: using one that frames the scene's bounds");
    }
    return scene;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw SceneError(path_ + ": " + message);
  }
  void warn(const std::string& message) {
    std::string text = path_ + ": " + message;
    if (std::find(warnings_.begin(), warnings_.end(), text) == warnings_.end())
      warnings_.push_back(text);
  }

  void read_model() {
    std::error_code ec;
    if (!fs::is_regular_file(path_, ec)) fail("no such file");
    FileAccess access{fs::path(path_).parent_path(), path_, {}};
    tinygltf::TinyGLTF gltf;
    gltf.SetFsCallbacks({file_exists, keep_path, read_file, refuse_write, &access});
    gltf.SetImageLoader(keep_image_undecoded, nullptr);
    std::string err, warn_text;
    bool binary = fs::path(path_).extension() == ".glb";
    bool ok = binary ? gltf.LoadBinaryFromFile(&model_, &err, &warn_text, path_)
                     : gltf.LoadASCIIFromFile(&model_, &err, &warn_text, path_);
    if (!access.refusal.empty()) fail(access.refusal);
    if (!ok) {
      while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
      fail("not a valid glTF file: " + (err.empty() ? std::string("unknown error") : err));
    }
    std::istringstream lines(warn_text);
    for (std::string line; std::getline(lines, line);)
      if (!line.empty() && line.find("File not found") == std::string::npos &&
          line.find("Failed to load external") == std::string::npos)
        warn(line);
  }

  // --- materials ---

  void load_materials(Scene& scene) {
    for (size_t i = 0; i < model_.materials.size(); ++i) {
      const auto& m = model_.materials[i];
      std::string name = "material " + std::to_string(i) + (m.name.empty() ? "" : " '" + m.name + "'");
      Material out;
      out.name = m.name.empty() ? "material " + std::to_string(i) : m.name;
      const auto& pbr = m.pbrMetallicRoughness;
      out.albedo = finite_colour(pbr.baseColorFactor, name + " baseColorFactor");
      out.albedo_texture = texture_slot(pbr.baseColorTexture, name + " baseColorTexture", scene);
      if (pbr.metallicFactor > 0) warn(name + ": metallic surfaces are rendered as Lambertian");
      if (m.normalTexture.index >= 0) warn(name + ": normalTexture is ignored");
      if (m.occlusionTexture.index >= 0) warn(name + ": occlusionTexture is ignored");
      out.emission_texture = texture_slot(m.emissiveTexture, name + " emissiveTexture", scene);
      if (m.alphaMode != "OPAQUE") warn(name + ": alphaMode " + m.alphaMode + " is ignored (opaque)");
      float strength = 1.0f;
      for (const auto& [ext, value] : m.extensions) {
        if (ext == "KHR_materials_emissive_strength" && value.Has("emissiveStrength")) {
          strength = float(value.Get("emissiveStrength").GetNumberAsDouble());
          if (!std::isfinite(strength) || strength < 0) fail(name + ": emissiveStrength must be finite and non-negative");
        } else {
          warn(name + ": extension " + ext + " is ignored");
        }
      }
      out.emission = finite_colour(m.emissiveFactor, name + " emissiveFactor") * strength;
      if (glm::any(glm::greaterThan(out.albedo, glm::vec3(1.0f))))
        fail(name + ": baseColorFactor above 1 would create energy");
      scene.materials.push_back(out);
    }
    default_material_ = uint32_t(scene.materials.size());
    Material fallback;
    fallback.name = "glTF default material";
    fallback.albedo = glm::vec3(1.0f);
    scene.materials.push_back(fallback);
  }

  // The scene texture for a material's texture reference, decoded on first use; none (and
  // a warning) where the image cannot be had.
  TextureSlot texture_slot(const tinygltf::TextureInfo& info, const std::string& what, Scene& scene) {
    if (info.index < 0) return {};
    if (info.index >= int(model_.textures.size())) fail(what + ": texture " + std::to_string(info.index) + " does not exist");
    if (info.texCoord < 0 || info.texCoord > 7) fail(what + ": texCoord " + std::to_string(info.texCoord) + " out of range");
    for (const auto& [ext, value] : info.extensions) warn(what + ": extension " + ext + " is ignored");
    auto cached = texture_of_.find(info.index);
    if (cached != texture_of_.end()) return {cached->second, info.texCoord};
    int index = decode_texture(info.index, what, scene);
    texture_of_[info.index] = index;
    return {index, info.texCoord};
  }

  int decode_texture(int texture_index, const std::string& what, Scene& scene) {
    const auto& texture = model_.textures[texture_index];
    if (texture.source < 0 || texture.source >= int(model_.images.size())) {
      warn(what + ": texture " + std::to_string(texture_index) + " has no image; using the factor alone");
      return -1;
    }
    const auto& image = model_.images[texture.source];
    std::string image_name = "image " + std::to_string(texture.source) + (image.uri.empty() ? "" : " '" + image.uri + "'");
    if (image.image.empty()) {
      warn(what + ": " + image_name + " cannot be read; using the factor alone");
      return -1;
    }
    if (!decode_image_) {
      warn(what + ": no image decoder; using the factor alone");
      return -1;
    }
    std::string name = image.uri;
    if (name.empty()) name = image.mimeType == "image/jpeg" ? "embedded.jpg" : "embedded.png";
    DecodedImage decoded;
    if (std::string error = decode_image_(image.image, name, decoded); !error.empty()) {
      warn(what + ": " + image_name + " cannot be decoded (" + error + "); using the factor alone");
      return -1;
    }
    if (decoded.width <= 0 || decoded.height <= 0 || decoded.channels <= 0 ||
        decoded.values.size() != size_t(decoded.width) * decoded.height * decoded.channels) {
      warn(what + ": " + image_name + " decoded to an empty or inconsistent image; using the factor alone");
      return -1;
    }
    Texture t;
    t.name = image_name;
    t.width = decoded.width;
    t.height = decoded.height;
    // glTF colour textures are sRGB-encoded; grey images give the same value to R, G, B.
    t.texels.resize(size_t(t.width) * t.height);
    for (size_t i = 0; i < t.texels.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        float v = decoded.values[i * decoded.channels + std::min(c, std::min(decoded.channels, 3) - 1)];
        if (!std::isfinite(v)) fail(image_name + ": texel " + std::to_string(i) + " is not finite");
        t.texels[i][c] = srgb_to_linear(std::clamp(v, 0.0f, 1.0f));
      }
    if (texture.sampler >= 0 && texture.sampler < int(model_.samplers.size())) {
      const auto& sampler = model_.samplers[texture.sampler];
      t.wrap_s = wrap_mode(sampler.wrapS);
      t.wrap_t = wrap_mode(sampler.wrapT);
    }
    scene.textures.push_back(std::move(t));
    return int(scene.textures.size()) - 1;
  }

  static Wrap wrap_mode(int gl) {
    if (gl == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return Wrap::clamp;
    if (gl == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return Wrap::mirror;
    return Wrap::repeat;
  }

  glm::vec3 finite_colour(const std::vector<double>& v, const std::string& what) {
    if (v.size() < 3) fail(what + ": needs at least 3 components");
    glm::vec3 c{float(v[0]), float(v[1]), float(v[2])};
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || glm::any(glm::lessThan(c, glm::vec3(0.0f))))
      fail(what + ": components must be finite and non-negative");
    return c;
  }

  // --- nodes ---

  // --- animation ---

  // One animated property of a node: keyframe times and values (xyz, or a quaternion xyzw).
  struct Track {
    std::vector<float> times;
    std::vector<glm::vec4> values;
    bool step = false;
  };
  struct NodeTracks {
    std::optional<Track> translation, rotation, scale;
  };

  std::vector<float> floats(int accessor_index, const std::string& what, int components) {
    View v = accessor(accessor_index, what, {TINYGLTF_COMPONENT_TYPE_FLOAT}, components);
    std::vector<float> out(v.count * size_t(components));
    for (size_t i = 0; i < v.count; ++i) std::memcpy(&out[i * components], v.data + i * v.stride, 4 * size_t(components));
    for (size_t i = 0; i < out.size(); ++i)
      if (!std::isfinite(out[i])) fail(what + " (accessor " + std::to_string(accessor_index) + "): value " + std::to_string(i) + " is not finite");
    return out;
  }

  void load_animations() {
    for (size_t a = 0; a < model_.animations.size(); ++a) {
      const auto& animation = model_.animations[a];
      std::string name = "animation " + std::to_string(a) + (animation.name.empty() ? "" : " '" + animation.name + "'");
      for (size_t c = 0; c < animation.channels.size(); ++c) {
        const auto& channel = animation.channels[c];
        std::string what = name + " channel " + std::to_string(c);
        if (channel.target_path == "weights") {
          warn(what + ": morph target weights are not supported; ignored");
          continue;
        }
        if (channel.target_node < 0 || channel.target_node >= int(model_.nodes.size())) fail(what + ": target node does not exist");
        if (model_.nodes[channel.target_node].matrix.size() == 16) fail(what + ": animates a node given by a matrix");
        if (channel.sampler < 0 || channel.sampler >= int(animation.samplers.size())) fail(what + ": sampler does not exist");
        const auto& sampler = animation.samplers[channel.sampler];
        int components = channel.target_path == "rotation" ? 4 : 3;
        if (channel.target_path != "rotation" && channel.target_path != "translation" && channel.target_path != "scale")
          fail(what + ": unknown target path '" + channel.target_path + "'");
        Track track;
        track.step = sampler.interpolation == "STEP";
        track.times = floats(sampler.input, what + " input", 1);
        for (size_t i = 1; i < track.times.size(); ++i)
          if (!(track.times[i] > track.times[i - 1])) fail(what + ": keyframe times must increase");
        std::vector<float> values = floats(sampler.output, what + " output", components);
        // A cubic spline stores (in-tangent, value, out-tangent) per key: keep the values.
        bool cubic = sampler.interpolation == "CUBICSPLINE";
        if (cubic) warn(what + ": CUBICSPLINE is rendered as linear interpolation between its keys");
        size_t per_key = cubic ? 3 : 1;
        if (values.size() != track.times.size() * per_key * components)
          fail(what + ": " + std::to_string(values.size() / components) + " output values for " +
               std::to_string(track.times.size()) + " keys");
        for (size_t k = 0; k < track.times.size(); ++k) {
          const float* v = &values[(k * per_key + (cubic ? 1 : 0)) * components];
          track.values.emplace_back(v[0], v[1], v[2], components == 4 ? v[3] : 0.0f);
        }
        NodeTracks& tracks = animated_[channel.target_node];
        (channel.target_path == "translation" ? tracks.translation
         : channel.target_path == "rotation"  ? tracks.rotation
                                              : tracks.scale) = std::move(track);
      }
    }
  }

  // The value of a track at time t: held before the first key and after the last.
  static glm::vec4 sample(const Track& track, float t, bool rotation) {
    size_t i = size_t(std::upper_bound(track.times.begin(), track.times.end(), t) - track.times.begin());
    if (i == 0) return track.values.front();
    if (i == track.times.size() || track.step) return track.values[i - 1];
    float f = (t - track.times[i - 1]) / (track.times[i] - track.times[i - 1]);
    glm::vec4 a = track.values[i - 1], b = track.values[i];
    if (!rotation) return glm::mix(a, b, f);
    glm::quat q = glm::slerp(glm::quat(a.w, a.x, a.y, a.z), glm::quat(b.w, b.x, b.y, b.z), f);
    return {q.x, q.y, q.z, q.w};
  }

  // The shutter's step times: motion_steps of them over [open, close] when something moves.
  void choose_shutter(const SceneLoadOptions& options, Scene& scene) {
    std::pair<float, float> shutter{0.0f, 0.0f};
    if (options.shutter) {
      shutter = *options.shutter;
    } else if (const tinygltf::Node* camera = camera_node(options); camera && camera->extras.Has("shutter")) {
      const auto& v = camera->extras.Get("shutter");
      if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
        fail("camera node '" + camera->name + "': extras.shutter must be [open, close]");
      shutter = {float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble())};
    }
    if (!std::isfinite(shutter.first) || !std::isfinite(shutter.second) || shutter.second < shutter.first)
      fail("the shutter interval must be finite with open <= close");
    scene.shutter_open = shutter.first, scene.shutter_close = shutter.second;
    int steps = !animated_.empty() && shutter.second > shutter.first ? motion_steps : 1;
    for (int k = 0; k < steps; ++k)
      step_times_.push_back(steps == 1 ? shutter.first
                                       : shutter.first + (shutter.second - shutter.first) * float(k) / float(steps - 1));
  }

  // The camera node the options select, searched in node order.
  const tinygltf::Node* camera_node(const SceneLoadOptions& options) const {
    for (const auto& node : model_.nodes) {
      if (node.camera < 0 || node.camera >= int(model_.cameras.size())) continue;
      if (options.camera.empty() || node.name == options.camera || model_.cameras[node.camera].name == options.camera)
        return &node;
    }
    return nullptr;
  }

  // --- nodes ---

  glm::mat4 local_transform(int index, float time) const {
    const auto& n = model_.nodes[index];
    if (n.matrix.size() == 16) {
      glm::mat4 m;
      for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = float(n.matrix[i]);  // column-major
      return m;
    }
    glm::vec3 translation(0.0f), scale(1.0f);
    glm::quat rotation(1.0f, 0.0f, 0.0f, 0.0f);
    if (n.translation.size() == 3) translation = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
    if (n.rotation.size() == 4)
      rotation = glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
    if (n.scale.size() == 3) scale = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
    if (auto it = animated_.find(index); it != animated_.end()) {
      const NodeTracks& tracks = it->second;
      if (tracks.translation) translation = glm::vec3(sample(*tracks.translation, time, false));
      if (tracks.scale) scale = glm::vec3(sample(*tracks.scale, time, false));
      if (tracks.rotation) {
        glm::vec4 q = sample(*tracks.rotation, time, true);
        rotation = glm::quat(q.w, q.x, q.y, q.z);
      }
    }
    return glm::translate(glm::mat4(1.0f), translation) * glm::mat4_cast(glm::normalize(rotation)) *
           glm::scale(glm::mat4(1.0f), scale);
  }

  // `parents` holds the parent's world transform at each step time.
  void visit(int index, const std::vector<glm::mat4>& parents, Scene& scene, const SceneLoadOptions& options,
             int depth) {
    if (index < 0 || index >= int(model_.nodes.size())) fail("node " + std::to_string(index) + " does not exist");
    // glTF node graphs are trees; a deeper chain than there are nodes is a cycle.
    if (depth > int(model_.nodes.size())) fail("node " + std::to_string(index) + " is part of a cycle");
    const auto& node = model_.nodes[index];
    std::string name = "node " + std::to_string(index) + (node.name.empty() ? "" : " '" + node.name + "'");
    std::vector<glm::mat4> worlds(parents.size());
    for (size_t k = 0; k < parents.size(); ++k) {
      worlds[k] = parents[k] * local_transform(index, step_times_[k]);
      for (int i = 0; i < 16; ++i)
        if (!std::isfinite(glm::value_ptr(worlds[k])[i])) fail(name + ": transform is not finite");
    }
    if (node.mesh >= 0) add_mesh(node.mesh, worlds, name, scene);
    if (node.camera >= 0) consider_camera(node, worlds, name, scene, options);
    for (int child : node.children) visit(child, worlds, scene, options, depth + 1);
  }

  // A camera's frame has no scale: keep its rotation and translation.
  static glm::mat4 camera_frame(const glm::mat4& world) {
    return glm::mat4(glm::vec4(glm::normalize(glm::vec3(world[0])), 0.0f),
                     glm::vec4(glm::normalize(glm::vec3(world[1])), 0.0f),
                     glm::vec4(glm::normalize(glm::vec3(world[2])), 0.0f), world[3]);
  }

  void consider_camera(const tinygltf::Node& node, const std::vector<glm::mat4>& worlds, const std::string& name,
                       Scene& scene, const SceneLoadOptions& options) {
    if (node.camera >= int(model_.cameras.size())) fail(name + ": camera " + std::to_string(node.camera) + " does not exist");
    const auto& cam = model_.cameras[node.camera];
    bool wanted = options.camera.empty() ? !camera_found_
                                         : (node.name == options.camera || cam.name == options.camera);
    if (!wanted) return;
    if (cam.type != "perspective") fail(name + ": camera type '" + cam.type + "' is not supported (perspective only)");
    Camera c;
    c.to_world = camera_frame(worlds[0]);
    if (std::any_of(worlds.begin(), worlds.end(), [&](const glm::mat4& w) { return w != worlds[0]; }))
      for (const auto& w : worlds) c.steps.push_back(camera_frame(w));
    c.yfov = float(cam.perspective.yfov);
    if (cam.perspective.aspectRatio > 0) c.aspect = float(cam.perspective.aspectRatio);
    if (!(c.yfov > 0 && c.yfov < 3.1f)) fail(name + ": yfov must be in (0, pi)");
    c.focus_distance = 1.0f;
    if (node.extras.IsObject()) {
      auto number = [&](const char* key, float& out) {
        if (!node.extras.Has(key)) return;
        const auto& v = node.extras.Get(key);
        if (!v.IsNumber() || !std::isfinite(v.GetNumberAsDouble()) || v.GetNumberAsDouble() < 0)
          fail(name + ": extras." + key + " must be a non-negative number");
        out = float(v.GetNumberAsDouble());
      };
      number("aperture_radius", c.aperture_radius);
      number("focus_distance", c.focus_distance);
    }
    if (c.aperture_radius > 0 && !(c.focus_distance > 0)) fail(name + ": extras.focus_distance must be positive with an aperture");
    scene.camera = c;
    camera_found_ = true;
  }

  // --- accessors ---

  // A validated view of an accessor's elements: `count` elements of `components` values.
  struct View {
    const unsigned char* data;
    size_t stride, count;
    int component_type, components;
  };

  View accessor(int index, const std::string& what, std::initializer_list<int> types, int components) {
    std::string name = what + " (accessor " + std::to_string(index) + ")";
    if (index < 0 || index >= int(model_.accessors.size())) fail(name + ": does not exist");
    const auto& a = model_.accessors[index];
    if (a.sparse.isSparse) fail(name + ": sparse accessors are not supported");
    if (std::find(types.begin(), types.end(), a.componentType) == types.end())
      fail(name + ": component type " + std::to_string(a.componentType) + " not allowed here");
    int n = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (n != components) fail(name + ": has " + std::to_string(n) + " components, expected " + std::to_string(components));
    if (a.bufferView < 0 || a.bufferView >= int(model_.bufferViews.size())) fail(name + ": has no valid bufferView");
    const auto& bv = model_.bufferViews[a.bufferView];
    if (bv.buffer < 0 || bv.buffer >= int(model_.buffers.size())) fail(name + ": bufferView has no valid buffer");
    const auto& buffer = model_.buffers[bv.buffer].data;
    uint64_t element = uint64_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType))) * n;
    uint64_t stride = bv.byteStride ? bv.byteStride : element;
    if (stride < element) fail(name + ": byteStride smaller than an element");
    uint64_t count = a.count;
    if (count == 0 || count > (uint64_t(1) << 31)) fail(name + ": count " + std::to_string(count) + " out of range");
    // All in 64 bits: nothing here can overflow for inputs below 2^31 elements.
    uint64_t needed = uint64_t(a.byteOffset) + stride * (count - 1) + element;
    if (uint64_t(bv.byteOffset) + bv.byteLength > buffer.size())
      fail(name + ": bufferView " + std::to_string(a.bufferView) + " runs past the end of its buffer");
    if (needed > bv.byteLength) fail(name + ": runs past the end of bufferView " + std::to_string(a.bufferView));
    return {buffer.data() + bv.byteOffset + a.byteOffset, size_t(stride), size_t(count), a.componentType, n};
  }

  // The texture coordinate sets the primitive's material reads, as float pairs.
  void read_uvs(const tinygltf::Primitive& prim, const std::string& name, const Scene& scene, Mesh& out) {
    if (prim.material < 0 || prim.material >= int(scene.materials.size())) return;
    const Material& m = scene.materials[prim.material];
    int sets = 0;
    for (TextureSlot slot : {m.albedo_texture, m.emission_texture})
      if (slot.texture >= 0) sets = std::max(sets, slot.uv_set + 1);
    out.uvs.resize(sets);
    for (int set = 0; set < sets; ++set) {
      std::string attribute = "TEXCOORD_" + std::to_string(set);
      auto it = prim.attributes.find(attribute);
      if (it == prim.attributes.end()) {
        warn(name + ": no " + attribute + " for its material's textures; they read texel (0, 0)");
        out.uvs[set].assign(out.positions.size(), glm::vec2(0.0f));
        continue;
      }
      View v = accessor(it->second, name + " " + attribute,
                        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                        2);
      if (v.count != out.positions.size()) fail(name + ": " + attribute + " and POSITION counts differ");
      auto& uvs = out.uvs[set];
      uvs.resize(v.count);
      for (size_t i = 0; i < v.count; ++i) {
        const unsigned char* p = v.data + i * v.stride;
        for (int c = 0; c < 2; ++c) {
          float value;
          if (v.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT) std::memcpy(&value, p + 4 * c, 4);
          else if (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) value = p[c] / 255.0f;
          else { uint16_t s16; std::memcpy(&s16, p + 2 * c, 2); value = s16 / 65535.0f; }
          if (!std::isfinite(value)) fail(name + " " + attribute + ": element " + std::to_string(i) + " is not finite");
          uvs[i][c] = value;
        }
      }
    }
  }

  std::vector<glm::vec3> vec3s(int index, const std::string& what) {
    View v = accessor(index, what, {TINYGLTF_COMPONENT_TYPE_FLOAT}, 3);
    std::vector<glm::vec3> out(v.count);
    for (size_t i = 0; i < v.count; ++i) {
      std::memcpy(&out[i], v.data + i * v.stride, sizeof(glm::vec3));
      if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y) || !std::isfinite(out[i].z))
        fail(what + " (accessor " + std::to_string(index) + "): element " + std::to_string(i) + " is not finite");
    }
    return out;
  }

  std::vector<uint32_t> indices(int index, const std::string& what, size_t vertex_count) {
    View v = accessor(index, what,
                      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                       TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                      1);
    std::vector<uint32_t> out(v.count);
    for (size_t i = 0; i < v.count; ++i) {
      const unsigned char* p = v.data + i * v.stride;
      uint32_t value = 0;
      if (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) value = *p;
      else if (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) { uint16_t s; std::memcpy(&s, p, 2); value = s; }
      else std::memcpy(&value, p, 4);
      if (value >= vertex_count)
        fail(what + " (accessor " + std::to_string(index) + "): index " + std::to_string(value) + " at " +
             std::to_string(i) + " is not below the vertex count " + std::to_string(vertex_count));
      out[i] = value;
    }
    return out;
  }

  // --- meshes ---

  void add_mesh(int mesh_index, const std::vector<glm::mat4>& worlds, const std::string& node_name, Scene& scene) {
    if (mesh_index >= int(model_.meshes.size())) fail(node_name + ": mesh " + std::to_string(mesh_index) + " does not exist");
    const auto& mesh = model_.meshes[mesh_index];
    bool moving = std::any_of(worlds.begin(), worlds.end(), [&](const glm::mat4& w) { return w != worlds[0]; });
    bool flips = glm::determinant(glm::mat3(worlds[0])) < 0;  // mirrored: front faces turn
    for (const auto& w : worlds)
      if ((glm::determinant(glm::mat3(w)) < 0) != flips) fail(node_name + ": its mirroring changes during the shutter");
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const auto& prim = mesh.primitives[p];
      std::string name = "mesh " + std::to_string(mesh_index) + (mesh.name.empty() ? "" : " '" + mesh.name + "'") +
                         " primitive " + std::to_string(p);
      if (prim.mode != TINYGLTF_MODE_TRIANGLES) {
        warn(name + ": primitive mode " + std::to_string(prim.mode) + " is not supported (triangles only); skipped");
        continue;
      }
      auto position = prim.attributes.find("POSITION");
      if (position == prim.attributes.end()) fail(name + ": has no POSITION");
      Mesh out;
      out.name = mesh.name.empty() ? name : mesh.name;
      const std::vector<glm::vec3> local = vec3s(position->second, name + " POSITION");
      std::vector<glm::vec3> local_normals;
      if (auto normal = prim.attributes.find("NORMAL"); normal != prim.attributes.end()) {
        local_normals = vec3s(normal->second, name + " NORMAL");
        if (local_normals.size() != local.size()) fail(name + ": NORMAL and POSITION counts differ");
      }
      // World positions and normals at each step; a static mesh keeps step 0 only.
      for (size_t k = 0; k < (moving ? worlds.size() : 1); ++k) {
        std::vector<glm::vec3> positions(local.size()), normals(local_normals.size());
        glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(worlds[k])));
        for (size_t i = 0; i < local.size(); ++i) positions[i] = glm::vec3(worlds[k] * glm::vec4(local[i], 1.0f));
        for (size_t i = 0; i < local_normals.size(); ++i) {
          glm::vec3 n = normal_matrix * local_normals[i];
          normals[i] = glm::length(n) > 0 ? glm::normalize(n) : glm::vec3(0.0f);  // zero: use the face's
        }
        if (k == 0) out.positions = positions, out.normals = normals;
        if (moving) out.steps.push_back(std::move(positions)), out.normal_steps.push_back(std::move(normals));
      }
      if (out.normals.empty()) out.normal_steps.clear();
      read_uvs(prim, name, scene, out);
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) idx = indices(prim.indices, name + " indices", out.positions.size());
      else for (uint32_t i = 0; i < out.positions.size(); ++i) idx.push_back(i);
      if (idx.size() % 3 != 0) fail(name + ": index count " + std::to_string(idx.size()) + " is not a multiple of 3");
      size_t degenerate = 0;
      for (size_t t = 0; t < idx.size(); t += 3) {
        glm::uvec3 tri = flips ? glm::uvec3(idx[t], idx[t + 2], idx[t + 1]) : glm::uvec3(idx[t], idx[t + 1], idx[t + 2]);
        glm::vec3 e1 = out.positions[tri.y] - out.positions[tri.x], e2 = out.positions[tri.z] - out.positions[tri.x];
        if (!(glm::length(glm::cross(e1, e2)) > 0)) { ++degenerate; continue; }
        out.triangles.push_back(tri);
      }
      if (degenerate) warn(name + ": " + std::to_string(degenerate) + " zero-area triangles dropped");
      if (out.triangles.empty()) continue;
      if (prim.material >= int(scene.materials.size()) - 1) fail(name + ": material " + std::to_string(prim.material) + " does not exist");
      out.material = prim.material >= 0 ? uint32_t(prim.material) : default_material_;
      scene.meshes.push_back(std::move(out));
    }
  }

  static void compute_bounds(Scene& scene) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const auto& m : scene.meshes)
      for (const auto& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    scene.bounds_min = lo, scene.bounds_max = hi;
  }

  // Looks at the bounds' centre down -z from far enough to see the bounding sphere.
  static Camera framing_camera(const Scene& scene) {
    Camera c;
    glm::vec3 centre = 0.5f * (scene.bounds_min + scene.bounds_max);
    float radius = std::max(0.5f * glm::length(scene.bounds_max - scene.bounds_min), 1e-3f);
    c.yfov = 0.7f;
    float distance = radius / std::sin(0.5f * c.yfov);
    c.to_world = glm::translate(glm::mat4(1.0f), centre + glm::vec3(0, 0, distance));
    c.focus_distance = distance;
    return c;
  }

  std::string path_;
  std::vector<std::string>& warnings_;
  tinygltf::Model model_;
  uint32_t default_material_ = 0;
  bool camera_found_ = false;
  std::map<int, NodeTracks> animated_;  // node -> its animated properties
  std::vector<float> step_times_;       // animation times of the motion steps
  ImageDecoder decode_image_;
  std::map<int, int> texture_of_;  // glTF texture -> scene texture (or -1)
};

}  // namespace

Scene load_gltf_scene(const std::string& path, const SceneLoadOptions& options,
                      std::vector<std::string>& warnings) {
  return Loader(path, warnings).load(options);
}

}  // namespace pmj
