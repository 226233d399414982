// The image decoder for scene textures, through OpenImageIO (kept out of the renderer
// library: linking OpenImageIO costs every process ~0.18 s at start).
#pragma once

#include "render/gltf_scene.h"

namespace pmj {

std::string decode_image_with_oiio(const std::vector<unsigned char>& encoded, const std::string& name,
                                   DecodedImage& image);

}  // namespace pmj
