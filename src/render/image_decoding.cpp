#include "render/image_decoding.h"

#include <algorithm>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

namespace pmj {

std::string decode_image_with_oiio(const std::vector<unsigned char>& encoded, const std::string& name,
                                   DecodedImage& image) {
  // Decode from memory: the bytes came through the scene loader's checked file access.
  OIIO::Filesystem::IOMemReader memory(const_cast<unsigned char*>(encoded.data()), encoded.size());
  OIIO::ImageSpec config;
  void* proxy = &memory;
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  auto input = OIIO::ImageInput::open(name, &config);
  if (!input) return OIIO::geterror();
  const OIIO::ImageSpec& spec = input->spec();
  // The header's size is checked before anything is allocated for it.
  if (spec.width <= 0 || spec.height <= 0 || uint64_t(spec.width) * uint64_t(spec.height) > max_texture_pixels)
    return std::to_string(spec.width) + " x " + std::to_string(spec.height) + " pixels, beyond the " +
           std::to_string(max_texture_pixels) + " a texture may have";
  image.width = spec.width;
  image.height = spec.height;
  image.channels = std::clamp(spec.nchannels, 1, 4);  // colour and alpha; the rest is not read
  image.values.resize(size_t(spec.width) * spec.height * image.channels);
  if (!input->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::FLOAT, image.values.data()))
    return input->geterror();
  return {};
}

}  // namespace pmj
