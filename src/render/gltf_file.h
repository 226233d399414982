// Reading a glTF 2.0 file (.gltf with its external files or data URIs, or .glb) into
// tinygltf's model, with every check that needs no knowledge of what the scene means: the
// file's size, the GLB container's chunks, the JSON's nesting, the version, the required
// extensions, where external files may come from, and every buffer view against its buffer.
// What the model holds is then checked where it is used (gltf_scene.cpp).
#pragma once

#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace pmj {

// The deepest JSON nesting a scene may have: tinygltf's parser recurses once per level, and
// about 30,000 levels overflow the stack. Real glTF files nest about ten.
constexpr int max_json_depth = 512;

// The largest file (a .gltf, a .glb or a file one refers to) that is read: a GLB's own
// length field is 32 bits, and tinygltf holds sizes in ints in places.
constexpr uint64_t max_file_bytes = uint64_t(1) << 31;

struct GltfFile {
  tinygltf::Model model;
  // SHA-1 of the file's bytes and of every external file it read (each with its URI), in
  // the order read: what says that two renders, perhaps on different machines, are of the
  // same scene (film/merge.h).
  std::string content_hash;
};

// The one warning for an extension the file declares in extensionsUsed and pmjtrace does not
// support: what is rendered instead. Where the extension is met, nothing more is said.
std::string unsupported_extension_warning(const std::string& extension);

// Throws SceneError naming `path` and what is wrong. `warnings` gains tinygltf's warnings,
// and one for each unsupported extension in extensionsUsed.
GltfFile read_gltf_model(const std::string& path, std::vector<std::string>& warnings);

// The bytes of a regular file of at most max_file_bytes into `out`: "" on success, else why
// not (no such file, a directory, too large, unreadable).
std::string read_file_bytes(const std::string& path, std::vector<unsigned char>& out);

// Long texts from a file (a data URI, an unknown name) cut to at most about `limit`
// characters for a message.
std::string clipped(const std::string& text, size_t limit = 120);
// A message from a library with each long word (a data URI, say) clipped, so that the rest
// still reads.
std::string clipped_words(const std::string& message, size_t word_limit = 80);

}  // namespace pmj
