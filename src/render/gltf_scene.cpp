#include "render/gltf_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include "render/geometry.h"
#include "render/gltf_file.h"

namespace pmj {

namespace {

class Loader {
 public:
  Loader(const std::string& path, std::vector<std::string>& warnings)
      : path_(path), warnings_(warnings) {}

  Scene load(const SceneLoadOptions& options) {
    decode_image_ = options.decode_image;
    read_model();
    Scene scene;
    scene.source = path_;
    scene.content_hash = content_hash_;
    load_materials(scene);
    check_lights();
    int scene_index = model_.defaultScene >= 0 ? model_.defaultScene : 0;
    if (model_.scenes.empty()) fail("the file has no scene");
    if (scene_index >= int(model_.scenes.size())) fail("scene " + std::to_string(scene_index) + " does not exist");
    check_node_tree(model_.scenes[scene_index]);
    load_animations();
    choose_shutter(options, scene);
    std::vector<glm::mat4> roots(step_times_.size(), glm::mat4(1.0f));
    for (int node : model_.scenes[scene_index].nodes) visit(node, roots, scene, options, 0);
    if (scene.meshes.empty()) fail("the scene has no triangles");
    compute_bounds(scene);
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

  // An unsupported extension met on an object: read_gltf_model has warned once of each the
  // file declares; one that it does not declare (as glTF requires) is warned of once here.
  void unsupported(const std::string& extension, const std::string& where) {
    const auto& used = model_.extensionsUsed;
    if (std::find(used.begin(), used.end(), extension) != used.end() || !undeclared_.insert(extension).second) return;
    warn(where + ": " + unsupported_extension_warning(clipped(extension)) + " (nor does the file list it in extensionsUsed)");
  }

  void read_model() {
    GltfFile file = read_gltf_model(path_, warnings_);
    model_ = std::move(file.model);
    content_hash_ = std::move(file.content_hash);
  }

  // --- materials ---

  void load_materials(Scene& scene) {
    for (size_t i = 0; i < model_.materials.size(); ++i) {
      const auto& m = model_.materials[i];
      std::string name = "material " + std::to_string(i) + (m.name.empty() ? "" : " '" + m.name + "'");
      Material out;
      out.name = m.name.empty() ? "material " + std::to_string(i) : m.name;
      out.specular = 1.0f;  // glTF's dielectric has its specular layer unless KHR_materials_specular says otherwise
      const auto& pbr = m.pbrMetallicRoughness;
      out.albedo = finite_colour(pbr.baseColorFactor, name + " baseColorFactor");
      out.albedo_texture = texture_slot(pbr.baseColorTexture, name + " baseColorTexture", scene, Encoding::srgb);
      out.metallic = unit_factor(pbr.metallicFactor, name + " metallicFactor");
      out.roughness = unit_factor(pbr.roughnessFactor, name + " roughnessFactor");
      out.metallic_roughness_texture =
          texture_slot(pbr.metallicRoughnessTexture, name + " metallicRoughnessTexture", scene, Encoding::linear);
      if (m.normalTexture.index >= 0) {
        tinygltf::TextureInfo info;
        info.index = m.normalTexture.index, info.texCoord = m.normalTexture.texCoord;
        info.extensions = m.normalTexture.extensions;
        out.normal_texture = texture_slot(info, name + " normalTexture", scene, Encoding::linear);
        out.normal_scale = float(m.normalTexture.scale);
        if (!std::isfinite(out.normal_scale)) fail(name + " normalTexture: scale must be finite");
      }
      out.emission_texture = texture_slot(m.emissiveTexture, name + " emissiveTexture", scene, Encoding::srgb);
      read_alpha(m, name, out);
      out.double_sided = m.doubleSided;
      float strength = 1.0f;
      for (const auto& [ext, value] : m.extensions) {
        if (ext == "KHR_materials_emissive_strength" && value.Has("emissiveStrength")) {
          strength = float(value.Get("emissiveStrength").GetNumberAsDouble());
          if (!std::isfinite(strength) || strength < 0) fail(name + ": emissiveStrength must be finite and non-negative");
        } else if (ext == "KHR_materials_specular") {
          read_specular(value, name + " KHR_materials_specular", out);
        } else if (ext == "KHR_materials_ior") {
          read_ior(value, name + " KHR_materials_ior", out);
        } else {
          unsupported(ext, name);
        }
      }
      out.emission = finite_colour(m.emissiveFactor, name + " emissiveFactor") * strength;
      if (!std::isfinite(out.emission.x) || !std::isfinite(out.emission.y) || !std::isfinite(out.emission.z))
        fail(name + ": emissiveFactor times emissiveStrength is not finite in single precision");
      if (glm::any(glm::greaterThan(out.albedo, glm::vec3(1.0f))))
        fail(name + ": baseColorFactor above 1 would create energy");
      scene.materials.push_back(out);
    }
    default_material_ = uint32_t(scene.materials.size());
    Material fallback;  // glTF's default: white, metallic and rough
    fallback.name = "glTF default material";
    fallback.albedo = glm::vec3(1.0f);
    fallback.metallic = 1.0f;
    fallback.specular = 1.0f;
    scene.materials.push_back(fallback);
  }

  // alphaMode: MASK cuts out where alpha < alphaCutoff; BLEND is taken as MASK at 0.5, which
  // keeps every decision in the sequence module and the image free of a second noise.
  void read_alpha(const tinygltf::Material& m, const std::string& name, Material& out) {
    if (m.alphaMode == "OPAQUE") return;
    if (m.alphaMode != "MASK" && m.alphaMode != "BLEND")
      fail(name + ": alphaMode must be OPAQUE, MASK or BLEND, not '" + clipped(m.alphaMode) + "'");
    out.masked = true;
    const auto& factor = m.pbrMetallicRoughness.baseColorFactor;
    if (factor.size() != 4) fail(name + ": baseColorFactor needs 4 components");
    out.alpha = unit_factor(factor[3], name + " baseColorFactor alpha");
    if (m.alphaMode == "MASK") {
      if (!(m.alphaCutoff >= 0)) fail(name + ": alphaCutoff must be non-negative, not " + number(m.alphaCutoff));
      out.alpha_cutoff = float(m.alphaCutoff);
    }
  }

  // A material factor in [0, 1], as glTF requires.
  float unit_factor(double value, const std::string& what) const {
    if (!(value >= 0 && value <= 1)) fail(what + ": must be in [0, 1], not " + number(value));
    return float(value);
  }

  // KHR_materials_ior: 1.5 unless given; 0 stands for an infinite index (a mirror-like f0 of 1).
  void read_ior(const tinygltf::Value& value, const std::string& what, Material& out) {
    if (!value.IsObject()) fail(what + ": must be an object");
    if (!value.Has("ior")) return;
    const auto& ior = value.Get("ior");
    const double v = ior.IsNumber() ? ior.GetNumberAsDouble() : NAN;
    if (!(v == 0 || (v >= 1 && v <= 1e6))) fail(what + ": ior must be 0 or in [1, 1e6], not " + number(v));
    out.ior = float(v);  // dielectric_f0(0) is 1, as the extension means
  }

  // KHR_materials_specular's factors; its textures are not read.
  void read_specular(const tinygltf::Value& value, const std::string& what, Material& out) {
    if (!value.IsObject()) fail(what + ": must be an object");
    if (value.Has("specularFactor")) {
      const auto& factor = value.Get("specularFactor");
      if (!factor.IsNumber()) fail(what + ": specularFactor must be a number");
      out.specular = unit_factor(factor.GetNumberAsDouble(), what + " specularFactor");
    }
    if (value.Has("specularColorFactor")) {
      const auto& colour = value.Get("specularColorFactor");
      std::vector<double> components;
      for (int i = 0; colour.IsArray() && i < int(colour.ArrayLen()); ++i)
        components.push_back(colour.Get(i).IsNumber() ? colour.Get(i).GetNumberAsDouble() : -1.0);
      if (components.size() != 3) fail(what + ": specularColorFactor needs 3 components");
      out.specular_colour = finite_colour(components, what + " specularColorFactor");
    }
    for (const char* texture : {"specularTexture", "specularColorTexture"})
      if (value.Has(texture)) warn(what + ": " + texture + " is ignored (its factor is used alone)");
  }

  // How a texture's values are encoded: colours in sRGB, other data linearly.
  enum class Encoding { srgb, linear };

  // The scene texture for a material's texture reference, decoded on first use; none (and
  // a warning) where the image cannot be had.
  TextureSlot texture_slot(const tinygltf::TextureInfo& info, const std::string& what, Scene& scene,
                           Encoding encoding) {
    if (info.index < 0) return {};
    if (info.index >= int(model_.textures.size())) fail(what + ": texture " + std::to_string(info.index) + " does not exist");
    TextureSlot slot{-1, info.texCoord};
    for (const auto& [ext, value] : info.extensions) {
      if (ext == "KHR_texture_transform") read_texture_transform(value, what + " KHR_texture_transform", slot);
      else unsupported(ext, what);
    }
    if (slot.uv_set < 0 || slot.uv_set > 7) fail(what + ": texCoord " + std::to_string(slot.uv_set) + " out of range");
    auto cached = texture_of_.find({info.index, encoding});
    slot.texture = cached != texture_of_.end() ? cached->second : decode_texture(info.index, what, scene, encoding);
    texture_of_[{info.index, encoding}] = slot.texture;
    return slot;
  }

  // KHR_texture_transform: (u, v) -> offset + rotation(scale (u, v)), the rotation turning
  // the coordinates counter-clockwise (the image clockwise), and texCoord overriding the
  // slot's.
  void read_texture_transform(const tinygltf::Value& value, const std::string& what, TextureSlot& slot) {
    if (!value.IsObject()) fail(what + ": must be an object");
    auto pair = [&](const char* key, glm::vec2 fallback) {
      if (!value.Has(key)) return fallback;
      const auto& v = value.Get(key);
      if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
        fail(what + ": " + key + " must be two numbers");
      const glm::vec2 out(float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble()));
      if (!std::isfinite(out.x) || !std::isfinite(out.y)) fail(what + ": " + key + " must be finite");
      return out;
    };
    const glm::vec2 offset = pair("offset", glm::vec2(0.0f)), scale = pair("scale", glm::vec2(1.0f));
    float rotation = 0;
    if (value.Has("rotation")) {
      const auto& r = value.Get("rotation");
      rotation = r.IsNumber() ? float(r.GetNumberAsDouble()) : NAN;
      if (!std::isfinite(rotation)) fail(what + ": rotation must be a finite number");
    }
    if (value.Has("texCoord")) {
      if (!value.Get("texCoord").IsInt()) fail(what + ": texCoord must be an integer");
      slot.uv_set = value.Get("texCoord").GetNumberAsInt();
    }
    const float c = std::cos(rotation), s = std::sin(rotation);
    const glm::mat3 translate(glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(offset, 1));
    const glm::mat3 rotate(glm::vec3(c, -s, 0), glm::vec3(s, c, 0), glm::vec3(0, 0, 1));
    const glm::mat3 stretch(glm::vec3(scale.x, 0, 0), glm::vec3(0, scale.y, 0), glm::vec3(0, 0, 1));
    slot.transform = translate * rotate * stretch;
    slot.transformed = true;
  }

  int decode_texture(int texture_index, const std::string& what, Scene& scene, Encoding encoding) {
    const auto& texture = model_.textures[texture_index];
    // KHR_texture_basisu, EXT_texture_webp and the like name another image; the texture's
    // own source, if any, is the fallback every viewer can read.
    for (const auto& [ext, value] : texture.extensions) unsupported(ext, what + ": texture " + std::to_string(texture_index));
    if (texture.source < 0 || texture.source >= int(model_.images.size())) {
      // An image in an extension's format only: that extension's warning says so.
      if (texture.extensions.empty())
        warn(what + ": texture " + std::to_string(texture_index) + " has no image; using the factor alone");
      return -1;
    }
    const auto& image = model_.images[texture.source];
    std::string image_name =
        "image " + std::to_string(texture.source) + (image.uri.empty() ? "" : " '" + clipped(image.uri) + "'");
    const std::vector<unsigned char> encoded = image_bytes(image);
    if (encoded.empty()) {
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
    if (std::string error = decode_image_(encoded, name, decoded); !error.empty()) {
      warn(what + ": " + image_name + " cannot be decoded (" + clipped(error, 300) + "); using the factor alone");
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
    // glTF colour textures are sRGB-encoded, others linear; alpha is linear in both. Grey
    // images (with or without alpha) give their one value to R, G and B.
    t.texels.resize(size_t(t.width) * t.height);
    const bool grey = decoded.channels < 3, has_alpha = decoded.channels == 2 || decoded.channels == 4;
    if (has_alpha) t.alpha.resize(t.texels.size());
    auto texel = [&](size_t i, int c) {
      const float v = decoded.values[i * decoded.channels + c];
      if (!std::isfinite(v)) fail(image_name + ": texel " + std::to_string(i) + " is not finite");
      return std::clamp(v, 0.0f, 1.0f);
    };
    for (size_t i = 0; i < t.texels.size(); ++i) {
      for (int c = 0; c < 3; ++c) {
        const float v = texel(i, grey ? 0 : c);
        t.texels[i][c] = encoding == Encoding::srgb ? srgb_to_linear(v) : v;
      }
      if (has_alpha) t.alpha[i] = texel(i, decoded.channels - 1);
    }
    if (std::all_of(t.alpha.begin(), t.alpha.end(), [](float a) { return a == 1.0f; })) t.alpha.clear();
    if (texture.sampler >= 0 && texture.sampler < int(model_.samplers.size())) {
      const auto& sampler = model_.samplers[texture.sampler];
      t.wrap_s = wrap_mode(sampler.wrapS);
      t.wrap_t = wrap_mode(sampler.wrapT);
    }
    scene.textures.push_back(std::move(t));
    return int(scene.textures.size()) - 1;
  }

  // An image's encoded bytes: from its file or data URI, or from its buffer view (checked
  // against its buffer when the file was read).
  std::vector<unsigned char> image_bytes(const tinygltf::Image& image) const {
    if (image.bufferView < 0) return image.image;
    if (size_t(image.bufferView) >= model_.bufferViews.size()) return {};
    const auto& view = model_.bufferViews[size_t(image.bufferView)];
    const auto& data = model_.buffers[size_t(view.buffer)].data;
    return {data.begin() + std::ptrdiff_t(view.byteOffset), data.begin() + std::ptrdiff_t(view.byteOffset + view.byteLength)};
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

  // --- lights (KHR_lights_punctual) ---

  // Every light the file defines, checked as the extension defines it, before any node
  // places one.
  void check_lights() {
    for (size_t i = 0; i < model_.lights.size(); ++i) {
      const auto& light = model_.lights[i];
      const std::string name = "KHR_lights_punctual light " + std::to_string(i) +
                               (light.name.empty() ? "" : " '" + clipped(light.name) + "'");
      PunctualLight out;
      out.name = light.name.empty() ? "light " + std::to_string(i) : light.name;
      if (light.type == "point") out.type = PunctualLight::Type::point;
      else if (light.type == "spot") out.type = PunctualLight::Type::spot;
      else if (light.type == "directional") out.type = PunctualLight::Type::directional;
      else fail(name + ": type '" + clipped(light.type) + "' is not point, spot or directional");
      const glm::vec3 colour = light.color.empty() ? glm::vec3(1.0f) : finite_colour(light.color, name + " color");
      if (!std::isfinite(light.intensity) || light.intensity < 0) fail(name + ": intensity must be finite and non-negative");
      out.intensity = colour * float(light.intensity);
      if (!std::isfinite(out.intensity.x) || !std::isfinite(out.intensity.y) || !std::isfinite(out.intensity.z))
        fail(name + ": color times intensity is not finite in single precision");
      if (!std::isfinite(light.range) || light.range < 0) fail(name + ": range must be positive");
      out.range = float(light.range);
      if (out.type == PunctualLight::Type::spot) {
        const double inner = light.spot.innerConeAngle, outer = light.spot.outerConeAngle;
        if (!(inner >= 0 && inner < outer && outer <= 0.5 * 3.14159265358979323846 + 1e-6))
          fail(name + ": spot needs 0 <= innerConeAngle < outerConeAngle <= pi/2 (they are " + number(inner) + " and " +
               number(outer) + ")");
        out.cos_inner = float(std::cos(inner)), out.cos_outer = float(std::cos(outer));
      }
      lights_.push_back(out);
    }
  }

  // The light a node's extension names, placed at the node's origin, shining along its -z.
  void add_light(const tinygltf::Value& extension, const std::vector<glm::mat4>& worlds, const std::string& node_name,
                 Scene& scene) {
    const std::string what = node_name + " KHR_lights_punctual";
    if (!extension.IsObject() || !extension.Has("light") || !extension.Get("light").IsInt())
      fail(what + ": needs an integer 'light'");
    const int index = extension.Get("light").GetNumberAsInt();
    if (index < 0 || size_t(index) >= lights_.size()) fail(what + ": light " + std::to_string(index) + " does not exist");
    PunctualLight light = lights_[size_t(index)];
    const bool moving = std::any_of(worlds.begin(), worlds.end(), [&](const glm::mat4& w) { return w != worlds[0]; });
    for (size_t k = 0; k < (moving ? worlds.size() : 1); ++k) {
      const glm::vec3 position(worlds[k][3]), axis = glm::mat3(worlds[k]) * glm::vec3(0, 0, -1);
      if (!within_scene_bounds(position))
        fail(what + ": the light lies beyond the " + number(max_coordinate) + " units rays can reach");
      if (!(robust_length(axis) > 0)) fail(what + ": the node's transform has a zero scale, which gives the light no direction");
      light.positions.push_back(position);
      light.directions.push_back(robust_normalize(axis));
    }
    scene.punctual_lights.push_back(std::move(light));
  }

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
    for (size_t i = 0; i < v.count; ++i) std::memcpy(&out[i * components], v.element(i), 4 * size_t(components));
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

  // glTF's nodes form disjoint trees: every node has at most one parent, and a scene's roots
  // have none. Checked before any is visited, so that a node listed twice (a graph whose
  // instances double at every level) or a cycle is refused rather than followed.
  void check_node_tree(const tinygltf::Scene& roots) const {
    std::vector<int> parent(model_.nodes.size(), -1);
    auto node_name = [](int i) { return "node " + std::to_string(i); };
    for (size_t i = 0; i < model_.nodes.size(); ++i)
      for (int child : model_.nodes[i].children) {
        if (child < 0 || size_t(child) >= model_.nodes.size())
          fail(node_name(int(i)) + ": child " + std::to_string(child) + " does not exist");
        if (size_t(child) == i) fail(node_name(child) + " lists itself as a child");
        if (parent[size_t(child)] >= 0)
          fail(node_name(child) + " has two parents (" + node_name(parent[size_t(child)]) + " and " + node_name(int(i)) +
               "): glTF's node hierarchy is a set of trees, a node has at most one parent");
        parent[size_t(child)] = int(i);
      }
    std::vector<char> listed(model_.nodes.size(), 0);
    for (int root : roots.nodes) {
      if (root < 0 || size_t(root) >= model_.nodes.size()) fail("scene: root " + node_name(root) + " does not exist");
      if (parent[size_t(root)] >= 0)
        fail("scene: root " + node_name(root) + " is also a child of " + node_name(parent[size_t(root)]));
      if (listed[size_t(root)]++) fail("scene: root " + node_name(root) + " is listed twice");
    }
  }

  // `parents` holds the parent's world transform at each step time.
  void visit(int index, const std::vector<glm::mat4>& parents, Scene& scene, const SceneLoadOptions& options,
             int depth) {
    // check_node_tree made the hierarchy a set of trees; their depth bounds the recursion.
    if (depth > max_node_depth)
      fail("node " + std::to_string(index) + ": the node hierarchy is deeper than " + std::to_string(max_node_depth) +
           " levels");
    const auto& node = model_.nodes[index];
    std::string name = "node " + std::to_string(index) + (node.name.empty() ? "" : " '" + node.name + "'");
    std::vector<glm::mat4> worlds(parents.size());
    for (size_t k = 0; k < parents.size(); ++k) {
      worlds[k] = parents[k] * local_transform(index, step_times_[k]);
      for (int i = 0; i < 16; ++i)
        if (!std::isfinite(glm::value_ptr(worlds[k])[i])) fail(name + ": transform is not finite");
    }
    if (node.mesh >= 0) add_mesh(node.mesh, worlds, name, scene);
    if (node.mesh >= 0 && node.skin >= 0) warn(name + ": skins are not supported; its mesh is rendered in its bind pose");
    if (auto light = node.extensions.find("KHR_lights_punctual"); light != node.extensions.end())
      add_light(light->second, worlds, name, scene);
    if (node.camera >= 0) consider_camera(node, worlds, name, scene, options);
    for (int child : node.children) visit(child, worlds, scene, options, depth + 1);
  }

  // A camera's frame has no scale: keep its rotation and translation. A zero scale leaves
  // an axis zero, which check_camera refuses.
  static glm::mat4 camera_frame(const glm::mat4& world) {
    return glm::mat4(glm::vec4(robust_normalize(glm::vec3(world[0])), 0.0f),
                     glm::vec4(robust_normalize(glm::vec3(world[1])), 0.0f),
                     glm::vec4(robust_normalize(glm::vec3(world[2])), 0.0f), world[3]);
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
    if (c.aperture_radius > max_lens_extent || c.focus_distance > max_lens_extent)
      fail(name + ": extras.aperture_radius and extras.focus_distance must be at most " + number(max_lens_extent));
    for (const glm::mat4& frame : c.steps.empty() ? std::vector<glm::mat4>{c.to_world} : c.steps) {
      bool usable = true;
      for (int i = 0; i < 16; ++i) usable = usable && std::isfinite(glm::value_ptr(frame)[i]);
      for (int axis = 0; axis < 3; ++axis) usable = usable && glm::vec3(frame[axis]) != glm::vec3(0.0f);
      if (!usable) fail(name + ": its transform has a zero or non-finite scale, which gives the camera no frame");
      if (!within_scene_bounds(glm::vec3(frame[3]) + glm::vec3(c.aperture_radius)) ||
          !within_scene_bounds(glm::vec3(frame[3]) - glm::vec3(c.aperture_radius)))
        fail(name + ": the camera (with its lens) lies beyond the " + number(max_coordinate) + " units rays can reach");
    }
    scene.camera = c;
    camera_found_ = true;
  }

  // --- accessors ---

  // An accessor's elements, checked: `count` elements of `components` values, element i at
  // element(i): in the file's buffer, or for a sparse accessor in `dense`, its own copy.
  struct View {
    const unsigned char* in_buffer;
    size_t stride, count;
    int component_type, components;
    std::vector<unsigned char> dense;
    const unsigned char* element(size_t i) const { return (dense.empty() ? in_buffer : dense.data()) + i * stride; }
  };

  // An accessor without a buffer view holds zeros (and its sparse values) that no bytes of
  // the file back: at most this many elements, so that a count cannot allocate what the file
  // never held.
  static constexpr uint64_t max_unbacked_elements = uint64_t(1) << 20;

  // `count` elements of `element` bytes every `stride` from byte `offset` of buffer view
  // `view`, all inside it: in arithmetic that cannot wrap, whatever the numbers.
  const unsigned char* elements_in_view(int view, uint64_t offset, uint64_t count, uint64_t element, uint64_t stride,
                                        const std::string& name) const {
    if (view < 0 || size_t(view) >= model_.bufferViews.size())
      fail(name + ": bufferView " + std::to_string(view) + " does not exist");
    const auto& bv = model_.bufferViews[size_t(view)];
    const uint64_t length = bv.byteLength;
    if (offset > length || element > length - offset || (count - 1) > (length - offset - element) / stride)
      fail(name + ": " + std::to_string(count) + " elements of " + std::to_string(element) + " bytes every " +
           std::to_string(stride) + " from byteOffset " + std::to_string(offset) + " run past the " +
           std::to_string(length) + " bytes of bufferView " + std::to_string(view));
    // check_buffer_views put the view inside its buffer.
    return model_.buffers[size_t(bv.buffer)].data.data() + bv.byteOffset + offset;
  }

  View accessor(int index, const std::string& what, std::initializer_list<int> types, int components) {
    std::string name = what + " (accessor " + std::to_string(index) + ")";
    if (index < 0 || index >= int(model_.accessors.size())) fail(name + ": does not exist");
    const auto& a = model_.accessors[index];
    if (std::find(types.begin(), types.end(), a.componentType) == types.end())
      fail(name + ": component type " + std::to_string(a.componentType) + " not allowed here");
    int n = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (n != components) fail(name + ": has " + std::to_string(n) + " components, expected " + std::to_string(components));
    const uint64_t element = uint64_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType))) * n;
    const uint64_t count = a.count;
    if (count == 0) fail(name + ": count is 0");
    View v{nullptr, size_t(element), size_t(0), a.componentType, n, {}};
    if (a.bufferView >= 0) {
      if (size_t(a.bufferView) >= model_.bufferViews.size())
        fail(name + ": bufferView " + std::to_string(a.bufferView) + " does not exist");
      const uint64_t view_stride = model_.bufferViews[size_t(a.bufferView)].byteStride;
      const uint64_t stride = view_stride ? view_stride : element;
      if (stride < element) fail(name + ": byteStride " + std::to_string(stride) + " is smaller than an element");
      v.in_buffer = elements_in_view(a.bufferView, a.byteOffset, count, element, stride, name);
      v.stride = size_t(stride);
    } else if (!a.sparse.isSparse) {
      fail(name + ": has neither a bufferView nor sparse values");
    } else if (count > max_unbacked_elements) {
      fail(name + ": count " + std::to_string(count) + " without a bufferView exceeds " +
           std::to_string(max_unbacked_elements));
    }
    v.count = size_t(count);
    if (a.sparse.isSparse) densify_sparse(a, name, v);
    return v;
  }

  // The accessor's elements copied tightly into `v.dense`, with its sparse substitutions.
  void densify_sparse(const tinygltf::Accessor& a, const std::string& name, View& v) const {
    const size_t element = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType))) * size_t(v.components);
    std::vector<unsigned char> dense(v.count * element, 0);
    if (v.in_buffer)
      for (size_t i = 0; i < v.count; ++i) std::memcpy(&dense[i * element], v.element(i), element);
    const auto& sparse = a.sparse;
    if (sparse.count < 1 || uint64_t(sparse.count) > v.count)
      fail(name + ": sparse count " + std::to_string(sparse.count) + " is outside 1.." + std::to_string(v.count));
    const int index_type = sparse.indices.componentType;
    if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(name + ": sparse indices have component type " + std::to_string(index_type));
    if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) fail(name + ": a sparse byteOffset is negative");
    const uint64_t index_size = uint64_t(tinygltf::GetComponentSizeInBytes(uint32_t(index_type)));
    const unsigned char* indices = elements_in_view(sparse.indices.bufferView, uint64_t(sparse.indices.byteOffset),
                                                    uint64_t(sparse.count), index_size, index_size, name + " sparse indices");
    const unsigned char* values = elements_in_view(sparse.values.bufferView, uint64_t(sparse.values.byteOffset),
                                                   uint64_t(sparse.count), element, element, name + " sparse values");
    for (size_t k = 0; k < size_t(sparse.count); ++k) {
      const uint32_t i = read_index(indices + k * index_size, index_type);
      if (i >= v.count)
        fail(name + ": sparse index " + std::to_string(i) + " is not below the count " + std::to_string(v.count));
      std::memcpy(&dense[size_t(i) * element], values + k * element, element);
    }
    v.dense = std::move(dense);
    v.stride = element;
  }

  static uint32_t read_index(const unsigned char* p, int component_type) {
    if (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return *p;
    if (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
      uint16_t s;
      std::memcpy(&s, p, 2);
      return s;
    }
    uint32_t value;
    std::memcpy(&value, p, 4);
    return value;
  }

  // The texture coordinate sets the primitive's material reads, as float pairs.
  void read_uvs(const tinygltf::Primitive& prim, const std::string& name, const Scene& scene, Mesh& out) {
    if (prim.material < 0 || prim.material >= int(scene.materials.size())) return;
    const Material& m = scene.materials[prim.material];
    int sets = 0;
    for (TextureSlot slot : {m.albedo_texture, m.emission_texture, m.metallic_roughness_texture, m.normal_texture})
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
      for (size_t i = 0; i < v.count; ++i)
        for (int c = 0; c < 2; ++c) uvs[i][c] = unit_component(v, i, c, name + " " + attribute);
    }
  }

  // COLOR_0: VEC3 or VEC4, float or normalized unsigned byte or short, clamped to [0, 1].
  void read_colours(const tinygltf::Primitive& prim, const std::string& name, Mesh& out) {
    auto it = prim.attributes.find("COLOR_0");
    if (it == prim.attributes.end()) return;
    const std::string what = name + " COLOR_0";
    const bool rgb = it->second >= 0 && size_t(it->second) < model_.accessors.size() &&
                     model_.accessors[size_t(it->second)].type == TINYGLTF_TYPE_VEC3;
    const View v = accessor(it->second, what,
                            {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                            rgb ? 3 : 4);
    if (v.count != out.positions.size()) fail(name + ": COLOR_0 and POSITION counts differ");
    out.colours.assign(v.count, glm::vec4(1.0f));
    for (size_t i = 0; i < v.count; ++i)
      for (int c = 0; c < (rgb ? 3 : 4); ++c) out.colours[i][c] = std::clamp(unit_component(v, i, c, what), 0.0f, 1.0f);
  }

  // Component c of element i of a float or normalized unsigned byte or short accessor.
  float unit_component(const View& v, size_t i, int c, const std::string& what) {
    const unsigned char* p = v.element(i);
    float value;
    if (v.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT) {
      std::memcpy(&value, p + 4 * c, 4);
    } else if (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
      value = p[c] / 255.0f;
    } else {
      uint16_t s16;
      std::memcpy(&s16, p + 2 * c, 2);
      value = s16 / 65535.0f;
    }
    if (!std::isfinite(value)) fail(what + ": element " + std::to_string(i) + " is not finite");
    return value;
  }

  std::vector<glm::vec3> vec3s(int index, const std::string& what) {
    View v = accessor(index, what, {TINYGLTF_COMPONENT_TYPE_FLOAT}, 3);
    std::vector<glm::vec3> out(v.count);
    for (size_t i = 0; i < v.count; ++i) {
      std::memcpy(&out[i], v.element(i), sizeof(glm::vec3));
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
      const uint32_t value = read_index(v.element(i), v.component_type);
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
      // A compressed primitive may keep uncompressed accessors as its fallback.
      const bool fallback = position->second >= 0 && size_t(position->second) < model_.accessors.size() &&
                            model_.accessors[size_t(position->second)].bufferView >= 0;
      for (const auto& [ext, value] : prim.extensions) {
        if (!fallback) fail(name + ": is compressed with " + ext + ", which pmjtrace does not support");
        unsupported(ext, name);
      }
      Mesh out;
      out.name = mesh.name.empty() ? name : mesh.name;
      const std::vector<glm::vec3> local = vec3s(position->second, name + " POSITION");
      std::vector<glm::vec3> local_normals;
      if (auto normal = prim.attributes.find("NORMAL"); normal != prim.attributes.end()) {
        local_normals = vec3s(normal->second, name + " NORMAL");
        if (local_normals.size() != local.size()) fail(name + ": NORMAL and POSITION counts differ");
      }
      // World positions and normals at each step; a static mesh keeps step 0 only.
      const size_t steps = moving ? worlds.size() : 1;
      scene_vertices_ += uint64_t(local.size()) * steps;
      if (scene_vertices_ > max_scene_vertices)
        fail(name + " (in " + node_name + "): the scene's instances hold more than " +
             std::to_string(max_scene_vertices) + " vertices");
      for (size_t k = 0; k < steps; ++k) {
        std::vector<glm::vec3> positions(local.size()), normals(local_normals.size());
        glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(worlds[k])));
        for (size_t i = 0; i < local.size(); ++i) {
          positions[i] = glm::vec3(worlds[k] * glm::vec4(local[i], 1.0f));
          if (!within_scene_bounds(positions[i]))
            fail(name + " POSITION (in " + node_name + "): vertex " + std::to_string(i) + " lies at (" +
                 number(positions[i].x) + ", " + number(positions[i].y) + ", " + number(positions[i].z) +
                 "), beyond the " + number(max_coordinate) + " units rays can reach");
        }
        for (size_t i = 0; i < local_normals.size(); ++i) {
          glm::vec3 n = normal_matrix * local_normals[i];
          normals[i] = glm::length(n) > 0 ? glm::normalize(n) : glm::vec3(0.0f);  // zero: use the face's
        }
        if (k == 0) out.positions = positions, out.normals = normals;
        if (moving) out.steps.push_back(std::move(positions)), out.normal_steps.push_back(std::move(normals));
      }
      if (out.normals.empty()) out.normal_steps.clear();
      read_uvs(prim, name, scene, out);
      read_colours(prim, name, out);
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) idx = indices(prim.indices, name + " indices", out.positions.size());
      else for (uint32_t i = 0; i < out.positions.size(); ++i) idx.push_back(i);
      if (idx.size() % 3 != 0) fail(name + ": index count " + std::to_string(idx.size()) + " is not a multiple of 3");
      size_t degenerate = 0;
      for (size_t t = 0; t < idx.size(); t += 3) {
        glm::uvec3 tri = flips ? glm::uvec3(idx[t], idx[t + 2], idx[t + 1]) : glm::uvec3(idx[t], idx[t + 1], idx[t + 2]);
        glm::vec3 e1 = out.positions[tri.y] - out.positions[tri.x], e2 = out.positions[tri.z] - out.positions[tri.x];
        if (!(robust_length(glm::cross(e1, e2)) > 0)) { ++degenerate; continue; }
        out.triangles.push_back(tri);
      }
      if (degenerate) warn(name + ": " + std::to_string(degenerate) + " zero-area triangles dropped");
      if (out.triangles.empty()) continue;
      if (prim.material >= int(scene.materials.size()) - 1) fail(name + ": material " + std::to_string(prim.material) + " does not exist");
      out.material = prim.material >= 0 ? uint32_t(prim.material) : default_material_;
      if (const TextureSlot& map = scene.materials[out.material].normal_texture; map.texture >= 0)
        tangent_frames(prim, name, worlds[0], flips, out.uvs[size_t(map.uv_set)], out);
      scene.meshes.push_back(std::move(out));
    }
  }

  // The tangent frame a normal map is read in, per vertex: from TANGENT (xyz transformed as
  // positions are, w the bitangent's handedness against NORMAL), or else from the texture
  // coordinates, each triangle's directions of increasing u and v summed over the triangles
  // around the vertex (Lengyel's construction; the shading normal orthonormalises them).
  void tangent_frames(const tinygltf::Primitive& prim, const std::string& name, const glm::mat4& world, bool flips,
                      const std::vector<glm::vec2>& uvs, Mesh& out) {
    const size_t n = out.positions.size();
    out.tangents.assign(n, glm::vec3(0.0f));
    out.bitangents.assign(n, glm::vec3(0.0f));
    if (auto tangent = prim.attributes.find("TANGENT"); tangent != prim.attributes.end() && !out.normals.empty()) {
      const std::vector<float> t = floats(tangent->second, name + " TANGENT", 4);
      if (t.size() != 4 * n) fail(name + ": TANGENT and POSITION counts differ");
      for (size_t i = 0; i < n; ++i) {
        out.tangents[i] = glm::mat3(world) * glm::vec3(t[4 * i], t[4 * i + 1], t[4 * i + 2]);
        const float handedness = (t[4 * i + 3] < 0) != flips ? -1.0f : 1.0f;
        out.bitangents[i] = handedness * glm::cross(out.normals[i], out.tangents[i]);
      }
      return;
    }
    for (const glm::uvec3& tri : out.triangles) {
      const glm::vec3 e1 = out.positions[tri.y] - out.positions[tri.x], e2 = out.positions[tri.z] - out.positions[tri.x];
      const glm::vec2 d1 = uvs[tri.y] - uvs[tri.x], d2 = uvs[tri.z] - uvs[tri.x];
      const float det = d1.x * d2.y - d2.x * d1.y;
      if (!(std::abs(det) > 0)) continue;  // no texture variation here: the vertex's other triangles decide
      const glm::vec3 t = (e1 * d2.y - e2 * d1.y) / det, b = (e2 * d1.x - e1 * d2.x) / det;
      if (!std::isfinite(t.x + t.y + t.z + b.x + b.y + b.z)) continue;
      for (uint32_t v : {tri.x, tri.y, tri.z}) out.tangents[v] += t, out.bitangents[v] += b;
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
    if (!within_scene_bounds(glm::vec3(c.to_world[3])))
      throw SceneError(scene.source + ": the scene is too large for a camera to frame it (give it a camera)");
    return c;
  }

  // A thin lens's radius and focus distance at most: the focus point of a ray at the image's
  // edge (up to ~1e6 times the focus distance, at a wide view and aspect) stays inside
  // max_coordinate, and its length's square inside float.
  static constexpr float max_lens_extent = 1e12f;

  static std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", v);
    return text;
  }

  // Deeper hierarchies than real scenes have (a few tens) would only deepen the recursion.
  static constexpr int max_node_depth = 1000;
  // Vertices over every instance and motion step, at most: 3 GiB of positions, far more than
  // the renderer's memory holds with its BVH, so that a mesh instanced by many nodes cannot
  // allocate without end.
  static constexpr uint64_t max_scene_vertices = uint64_t(1) << 28;

  std::string path_;
  std::vector<std::string>& warnings_;
  std::vector<PunctualLight> lights_;  // as the file defines them, not yet placed
  uint64_t scene_vertices_ = 0;
  tinygltf::Model model_;
  std::string content_hash_;
  uint32_t default_material_ = 0;
  bool camera_found_ = false;
  std::map<int, NodeTracks> animated_;  // node -> its animated properties
  std::vector<float> step_times_;       // animation times of the motion steps
  ImageDecoder decode_image_;
  std::set<std::string> undeclared_;  // unsupported extensions met but not in extensionsUsed
  std::map<std::pair<int, Encoding>, int> texture_of_;  // glTF texture -> scene texture (or -1)
};

}  // namespace

Scene load_gltf_scene(const std::string& path, const SceneLoadOptions& options,
                      std::vector<std::string>& warnings) {
  return Loader(path, warnings).load(options);
}

}  // namespace pmj
