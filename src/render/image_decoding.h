// The image decoder for scene textures, through OpenImageIO (a program that never calls it
// does not load OpenImageIO, which costs ~0.18 s at start).
#pragma once

#include "render/gltf_scene.h"

namespace pmj {

// The most pixels a texture may have: 8192 x 8192, the largest size glTF assets commonly
// use. Decoded to four floats and kept as three, that is 1.75 GiB; a header claiming more
// (65535 x 65535 would be 48 GiB) is refused before anything is allocated.
constexpr uint64_t max_texture_pixels = uint64_t(8192) * 8192;

// At most four channels (colour and alpha) are decoded.
std::string decode_image_with_oiio(const std::vector<unsigned char>& encoded, const std::string& name,
                                   DecodedImage& image);

}  // namespace pmj
