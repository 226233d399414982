#include "render/gltf_file.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <OpenImageIO/hash.h>

#include "render/gltf_scene.h"

namespace pmj {

namespace {

namespace fs = std::filesystem;

// The folder external files must come from, shared with tinygltf's callbacks.
struct FileAccess {
  fs::path folder;
  std::string refusal;  // why the last read was refused, for the error message
  OIIO::SHA1 content;   // of the scene's files (GltfFile::content_hash)
};

// A relative URI inside the scene's folder, or a reason to refuse it.
std::string check_relative_uri(const std::string& uri) {
  if (uri.find(':') != std::string::npos && uri.rfind("data:", 0) != 0)
    return "URI scheme not allowed (only relative files and data URIs): '" + clipped(uri) + "'";
  fs::path p(uri);
  if (p.is_absolute() || (!uri.empty() && (uri[0] == '/' || uri[0] == '\\')))
    return "absolute path not allowed: '" + clipped(uri) + "'";
  for (const auto& part : p)
    if (part == "..") return "'..' not allowed in '" + clipped(uri) + "'";
  return {};
}

// tinygltf asks about "folder/uri"; the checks apply to the URI as written. Returns the URI,
// or nothing, recording why, when it is refused.
std::optional<std::string> relative_uri(const std::string& path, FileAccess& access) {
  std::string uri = path;
  std::string prefix = access.folder.string();
  if (!prefix.empty() && uri.rfind(prefix + "/", 0) == 0) uri = uri.substr(prefix.size() + 1);
  if (std::string reason = check_relative_uri(uri); !reason.empty()) {
    if (access.refusal.empty()) access.refusal = reason;
    return std::nullopt;
  }
  return uri;
}

bool file_exists(const std::string& path, void* user) {
  auto& access = *static_cast<FileAccess*>(user);
  std::error_code ec;
  return relative_uri(path, access) && fs::is_regular_file(path, ec);
}

// No shell expansion of any kind: the path is used as written.
std::string keep_path(const std::string& path, void*) { return path; }

bool read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto& access = *static_cast<FileAccess*>(user);
  const std::optional<std::string> uri = relative_uri(path, access);
  if (!uri) {
    if (err) *err = access.refusal;
    return false;
  }
  if (std::string error = read_file_bytes(path, *out); !error.empty()) {
    if (err) *err = "'" + clipped(path) + "': " + error;
    return false;
  }
  // The URI as written, not the path: the same scene in another folder hashes the same.
  const std::string size = std::to_string(out->size());
  for (std::string_view field : {std::string_view(*uri), std::string_view(size)}) {
    access.content.append(field);
    access.content.append("", 1);  // a separator no URI holds
  }
  access.content.append(out->data(), out->size());
  return true;
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is not allowed";
  return false;
}

// Images are decoded by the renderer's decoder, not by tinygltf: keep the encoded bytes of
// files and data URIs. An image in a buffer view is left to the scene loader, which reads it
// through its checked view: tinygltf hands over a pointer it never checked against the buffer.
bool keep_image_undecoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                          const unsigned char* bytes, int size, void*) {
  if (image->bufferView < 0) image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

uint32_t little_endian_word(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// A GLB's JSON chunk, after checking the header and every chunk against the file's length
// (tinygltf lets a BIN chunk run 8 bytes past the end of the file).
std::string_view glb_json(const std::vector<unsigned char>& bytes, const std::string& path) {
  auto fail = [&](const std::string& why) -> std::string_view { throw SceneError(path + ": GLB: " + why); };
  if (bytes.size() < 20) return fail(std::to_string(bytes.size()) + " bytes, fewer than a header and one chunk");
  if (std::memcmp(bytes.data(), "glTF", 4) != 0) return fail("does not start with 'glTF'");
  const uint32_t version = little_endian_word(&bytes[4]), length = little_endian_word(&bytes[8]);
  if (version != 2) return fail("version " + std::to_string(version) + " (only glTF 2.0 is supported)");
  if (length != bytes.size())
    return fail("the header gives a length of " + std::to_string(length) + " bytes, the file has " +
                std::to_string(bytes.size()));
  std::string_view json;
  for (uint64_t at = 12, chunk = 0; at < length; ++chunk) {
    if (length - at < 8) return fail("chunk " + std::to_string(chunk) + " is cut short");
    const uint64_t size = little_endian_word(&bytes[at]), type = little_endian_word(&bytes[at + 4]);
    if (size > length - at - 8)
      return fail("chunk " + std::to_string(chunk) + " claims " + std::to_string(size) + " bytes, the file holds " +
                  std::to_string(length - at - 8) + " after its header");
    if (chunk == 0 && type != 0x4E4F534A) return fail("the first chunk is not JSON");
    if (chunk == 1 && type != 0x004E4942) return fail("the second chunk is not BIN");
    if (chunk == 0) json = {reinterpret_cast<const char*>(&bytes[at + 8]), size_t(size)};
    at += 8 + size;
  }
  return json;
}

// Refuses nesting beyond max_json_depth before any parser recurses into it.
void check_json_depth(std::string_view json, const std::string& path) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_json_depth)
        throw SceneError(path + ": JSON nests deeper than " + std::to_string(max_json_depth) + " levels (at byte " +
                         std::to_string(i) + ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// Extensions whose meaning the renderer models, or can do without when they are optional.
const std::set<std::string> supported_extensions = {"KHR_materials_emissive_strength", "KHR_materials_specular",
                                                     "KHR_materials_ior", "KHR_lights_punctual",
                                                     "KHR_texture_transform"};

// Every buffer view inside its buffer, in arithmetic that cannot wrap.
void check_buffer_views(const tinygltf::Model& model, const std::string& path) {
  for (size_t i = 0; i < model.bufferViews.size(); ++i) {
    const auto& view = model.bufferViews[i];
    const std::string name = path + ": bufferView " + std::to_string(i);
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
      throw SceneError(name + ": buffer " + std::to_string(view.buffer) + " does not exist");
    const uint64_t size = model.buffers[size_t(view.buffer)].data.size();
    if (view.byteOffset > size || view.byteLength > size - view.byteOffset) {
      // A compressed view's fallback buffer may hold no data at all.
      if (!view.extensions.empty())
        throw SceneError(name + ": its data is compressed with " + view.extensions.begin()->first +
                         ", which pmjtrace does not support, and its fallback buffer holds too few bytes");
      throw SceneError(name + ": byteOffset " + std::to_string(view.byteOffset) + " and byteLength " +
                       std::to_string(view.byteLength) + " run past the " + std::to_string(size) + " bytes of buffer " +
                       std::to_string(view.buffer));
    }
    if (view.byteStride != 0 && (view.byteStride < 4 || view.byteStride > 252))
      throw SceneError(name + ": byteStride " + std::to_string(view.byteStride) + " is outside 4..252");
  }
}

}  // namespace

std::string unsupported_extension_warning(const std::string& extension) {
  const std::string head = "uses the extension " + extension + ", which pmjtrace does not support: ";
  auto starts = [&](const char* prefix) { return extension.rfind(prefix, 0) == 0; };
  if (starts("KHR_materials_"))
    return head + "its materials are rendered without it, as their core metallic-roughness";
  if (extension == "KHR_texture_basisu" || starts("EXT_texture_") || starts("MSFT_texture_"))
    return head + "textures use their core fallback image, and a texture without one is left out";
  if (extension == "KHR_draco_mesh_compression" || extension == "EXT_meshopt_compression")
    return head + "its primitives are read from their uncompressed fallback";
  return head + "ignored, with what falls back on it";
}

std::string clipped(const std::string& text, size_t limit) {
  if (text.size() <= limit) return text;
  return text.substr(0, limit) + "... (" + std::to_string(text.size()) + " characters)";
}

std::string clipped_words(const std::string& message, size_t word_limit) {
  std::string out;
  for (size_t at = 0; at < message.size();) {
    const size_t end = std::min(message.find(' ', at), message.size());
    out += clipped(message.substr(at, end - at), word_limit);
    if (end < message.size()) out += ' ';
    at = end + 1;
  }
  return out;
}

GltfFile read_gltf_model(const std::string& path, std::vector<std::string>& warnings) {
  std::vector<unsigned char> bytes;
  if (std::string error = read_file_bytes(path, bytes); !error.empty()) throw SceneError(path + ": " + error);
  FileAccess access{fs::path(path).parent_path(), {}, {}};
  access.content.append(bytes.data(), bytes.size());
  const bool binary = fs::path(path).extension() == ".glb" || (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0);
  const std::string_view json =
      binary ? glb_json(bytes, path) : std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  check_json_depth(json, path);

  tinygltf::TinyGLTF gltf;
  gltf.SetFsCallbacks({file_exists, keep_path, read_file, refuse_write, &access});
  gltf.SetImageLoader(keep_image_undecoded, nullptr);
  tinygltf::Model model;
  std::string err, warn_text;
  bool ok;
  try {
    const std::string base = access.folder.string();
    ok = binary ? gltf.LoadBinaryFromMemory(&model, &err, &warn_text, bytes.data(), unsigned(bytes.size()), base)
                : gltf.LoadASCIIFromString(&model, &err, &warn_text, json.data(), unsigned(json.size()), base);
  } catch (const std::exception& e) {
    throw SceneError(path + ": not a valid glTF file: " + clipped(clipped_words(e.what()), 400));
  }
  if (!access.refusal.empty()) throw SceneError(path + ": " + access.refusal);
  if (model.asset.version.rfind("2.", 0) != 0 && !model.asset.version.empty())
    throw SceneError(path + ": glTF " + clipped(model.asset.version) + " is not supported (glTF 2.0 only)");
  for (const auto& extension : model.extensionsRequired)
    if (!supported_extensions.contains(extension))
      throw SceneError(path + ": requires the extension " + clipped(extension) + ", which pmjtrace does not support");
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw SceneError(path + ": not a valid glTF file: " + (err.empty() ? std::string("unknown error") : clipped(clipped_words(err), 400)));
  }
  std::istringstream lines(warn_text);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line.find("File not found") == std::string::npos &&
        line.find("Failed to load external") == std::string::npos)
      warnings.push_back(path + ": " + clipped(clipped_words(line), 400));
  for (const auto& extension : model.extensionsUsed)
    if (!supported_extensions.contains(extension))
      warnings.push_back(path + ": " + unsupported_extension_warning(clipped(extension)));
  check_buffer_views(model, path);
  return {std::move(model), access.content.digest()};
}

std::string read_file_bytes(const std::string& path, std::vector<unsigned char>& out) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return "is a directory, not a file";
  if (!fs::is_regular_file(path, ec)) return "no such file";
  const uint64_t size = fs::file_size(path, ec);
  if (ec) return "cannot read its size: " + ec.message();
  if (size > max_file_bytes)
    return std::to_string(size) + " bytes, more than the " + std::to_string(max_file_bytes) + " a file may have";
  std::ifstream in(path, std::ios::binary);
  out.resize(size_t(size));
  if (!in || !in.read(reinterpret_cast<char*>(out.data()), std::streamsize(size))) return "cannot read it";
  return {};
}

}  // namespace pmj
