#include "render/image_decoding.h"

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
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.values.resize(size_t(spec.width) * spec.height * spec.nchannels);
  if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.values.data()))
    return input->geterror();
  return {};
}

}  // namespace pmj
