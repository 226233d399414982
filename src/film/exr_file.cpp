#include "film/exr_file.h"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgba.h>

#include "film/atomic_file.h"

namespace pmj {

namespace {

const char* const class_names[2] = {"A", "B"};
const char* const colour_names[3] = {"R", "G", "B"};

// Every channel as a plane of 32-bit words, in the order the channels are listed.
struct Planes {
  std::vector<std::string> names;
  std::vector<Imf::PixelType> types;
  std::vector<std::vector<uint32_t>> data;

  uint32_t* add(const std::string& name, Imf::PixelType type, size_t n) {
    names.push_back(name);
    types.push_back(type);
    data.emplace_back(n);
    return data.back().data();
  }
};

// An exact sum's four words, least significant first.
const char* const word_names[4] = {"w0", "w1", "w2", "w3"};

Planes layout(size_t n) {
  Planes p;
  for (const char* c : colour_names) p.add(c, Imf::FLOAT, n);
  for (const char* k : class_names)
    for (const char* c : colour_names) p.add(std::string(k) + "." + c, Imf::FLOAT, n);
  p.add("spp", Imf::UINT, n);
  for (const char* k : class_names) {
    for (const char* c : colour_names)
      for (const char* w : word_names) p.add(std::string("state.") + k + "." + c + "." + w, Imf::UINT, n);
    p.add(std::string("state.") + k + ".count", Imf::UINT, n);
  }
  for (const char* c : colour_names)
    for (const char* w : word_names) p.add(std::string("state.squares.") + c + "." + w, Imf::UINT, n);
  p.add("state.next", Imf::UINT, n);
  return p;
}

template <int F>
void put_words(const ExactSum<F>& sum, Planes& planes, size_t& k, size_t i) {
  for (uint32_t word : sum.words()) planes.data[k++][i] = word;
}

template <int F>
ExactSum<F> get_words(const Planes& planes, size_t& k, size_t i) {
  std::array<uint32_t, 4> words;
  for (uint32_t& word : words) word = planes.data[k++][i];
  return ExactSum<F>::from_words(words);
}

Imf::FrameBuffer frame_buffer(Planes& p, int width) {
  Imf::FrameBuffer frame;
  for (size_t k = 0; k < p.names.size(); ++k)
    frame.insert(p.names[k], Imf::Slice(p.types[k], reinterpret_cast<char*>(p.data[k].data()), 4,
                                        size_t(4) * width));
  return frame;
}

uint32_t float_bits(double v) { return std::bit_cast<uint32_t>(float(v)); }

void write_exr_atomically(const std::string& path, Imf::Header& header, const Imf::FrameBuffer& frame) {
  // PIZ (wavelet and Huffman) over ZIP: on a render's float state layers, which deflate
  // hardly shrinks, it writes smaller files in less time.
  header.compression() = Imf::PIZ_COMPRESSION;
  write_atomically(path, "", [&](const std::string& temporary) {
    Imf::OutputFile file(temporary.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(header.dataWindow().max.y - header.dataWindow().min.y + 1);
  });
}

// The size of a file's data window, which must start at the origin.
std::pair<int, int> image_size(const Imf::Header& header) {
  Imath::Box2i window = header.dataWindow();
  if (window.min.x != 0 || window.min.y != 0) throw std::runtime_error("data window does not start at 0,0");
  return {window.max.x + 1, window.max.y + 1};
}

}  // namespace

void write_exr(const std::string& path, const Film& film, const RenderMetadata& metadata,
               std::span<const float> error) {
  const size_t n = size_t(film.width) * film.height;
  Planes planes = layout(n);
  if (!error.empty()) {
    uint32_t* plane = planes.add("error", Imf::FLOAT, n);
    for (size_t i = 0; i < n; ++i) plane[i] = std::bit_cast<uint32_t>(error[i]);
  }
  for (size_t i = 0; i < n; ++i) {
    const PixelSums& p = film.pixels[i];
    glm::dvec3 values[3] = {p.mean(), p.class_mean(0), p.class_mean(1)};
    size_t k = 0;
    for (const auto& v : values)
      for (int c = 0; c < 3; ++c) planes.data[k++][i] = float_bits(v[c]);
    planes.data[k++][i] = p.samples();
    for (int cls = 0; cls < 2; ++cls) {
      for (const auto& sum : p.sum[cls].channel) put_words(sum, planes, k, i);
      planes.data[k++][i] = p.count[cls];
    }
    for (const auto& sum : p.sum_squares.channel) put_words(sum, planes, k, i);
    planes.data[k++][i] = p.next;
  }
  Imf::Header header(film.width, film.height);
  for (size_t k = 0; k < planes.names.size(); ++k) header.channels().insert(planes.names[k], Imf::Channel(planes.types[k]));
  write_metadata(metadata, header);
  write_exr_atomically(path, header, frame_buffer(planes, film.width));
}

RenderFile read_exr_state(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    auto [width, height] = image_size(header);
    Film film(width, height);
    if (header.channels().findChannel("state.A.R.hi"))
      throw std::runtime_error("its state holds floating-point sums, from a pmjtrace older than exact merging: "
                               "render it again");
    Planes planes = layout(film.pixels.size());
    for (size_t k = 0; k < planes.names.size(); ++k)
      if (!header.channels().findChannel(planes.names[k]))
        throw std::runtime_error("no channel '" + planes.names[k] + "': not written by pmjtrace render");
    std::vector<float> error;
    Imf::FrameBuffer frame = frame_buffer(planes, width);
    if (header.channels().findChannel("error")) {
      error.resize(film.pixels.size());
      frame.insert("error", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(error.data()), 4, size_t(4) * width));
    }
    file.setFrameBuffer(frame);
    file.readPixels(0, height - 1);
    size_t state = 0;  // the first state channel
    while (planes.names[state].rfind("state.", 0) != 0) ++state;
    for (size_t i = 0; i < film.pixels.size(); ++i) {
      PixelSums& p = film.pixels[i];
      size_t k = state;
      for (int cls = 0; cls < 2; ++cls) {
        for (auto& sum : p.sum[cls].channel) sum = get_words<PixelSums::sum_fraction_bits>(planes, k, i);
        p.count[cls] = planes.data[k++][i];
      }
      for (auto& sum : p.sum_squares.channel) sum = get_words<PixelSums::square_fraction_bits>(planes, k, i);
      p.next = planes.data[k++][i];
    }
    return {std::move(film), read_metadata(header), std::move(error)};
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read the render state: " + e.what());
  }
}

namespace {

// The reference's layers after R, G, B.
const char* const reference_layers[2] = {"variance", "sample_variance"};

std::string reference_channel(int k) {  // k in 0..8
  return k < 3 ? colour_names[k] : std::string(reference_layers[k / 3 - 1]) + "." + colour_names[k % 3];
}

}  // namespace

void write_reference_exr(const std::string& path, const PixelEstimates& image, const RenderMetadata& metadata) {
  const size_t n = image.mean.size();
  std::vector<std::vector<Imath::half>> values(3, std::vector<Imath::half>(n));
  std::vector<std::vector<float>> variances(6, std::vector<float>(n));
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      values[c][i] = Imath::half(float(image.mean[i][c]));
      variances[c][i] = float(image.variance[i][c]);
      variances[3 + c][i] = float(image.sample_variance[i][c]);
    }
  std::vector<uint32_t> samples(image.samples.begin(), image.samples.end());
  Imf::Header header(image.width, image.height);
  Imf::FrameBuffer frame;
  for (int k = 0; k < 9; ++k) {
    const std::string name = reference_channel(k);
    // Variances stay 32-bit: a half float flushes those of dim, smooth pixels to zero.
    const Imf::PixelType type = k < 3 ? Imf::HALF : Imf::FLOAT;
    char* base = k < 3 ? reinterpret_cast<char*>(values[k].data()) : reinterpret_cast<char*>(variances[k - 3].data());
    const size_t size = k < 3 ? sizeof(Imath::half) : sizeof(float);
    header.channels().insert(name, Imf::Channel(type));
    frame.insert(name, Imf::Slice(type, base, size, size * size_t(image.width)));
  }
  header.channels().insert("spp", Imf::Channel(Imf::UINT));
  frame.insert("spp", Imf::Slice(Imf::UINT, reinterpret_cast<char*>(samples.data()), sizeof(uint32_t),
                                 sizeof(uint32_t) * size_t(image.width)));
  write_metadata(metadata, header);
  write_exr_atomically(path, header, frame);
}

PixelEstimates read_pixel_estimates(const std::string& path) {
  bool render_state;
  try {
    Imf::InputFile file(path.c_str());
    render_state = file.header().channels().findChannel("state.A.count") != nullptr;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read: " + e.what());
  }
  if (render_state) return pixel_estimates(read_exr_state(path).film);
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    auto [width, height] = image_size(header);
    const size_t n = size_t(width) * height;
    std::vector<std::vector<float>> planes(9, std::vector<float>(n));
    std::vector<uint32_t> samples(n);
    Imf::FrameBuffer frame;
    bool half[3];
    for (int k = 0; k < 10; ++k) {
      const std::string name = k < 9 ? reference_channel(k) : "spp";
      const Imf::Channel* channel = header.channels().findChannel(name);
      if (!channel)
        throw std::runtime_error("no channel '" + name + "': neither a render nor a reference written by pmjtrace");
      if (k < 3) half[k] = channel->type == Imf::HALF;
      if (k < 9)
        frame.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(planes[k].data()), sizeof(float),
                                      sizeof(float) * size_t(width)));
      else
        frame.insert(name, Imf::Slice(Imf::UINT, reinterpret_cast<char*>(samples.data()), sizeof(uint32_t),
                                      sizeof(uint32_t) * size_t(width)));
    }
    file.setFrameBuffer(frame);
    file.readPixels(0, height - 1);
    PixelEstimates image;
    image.width = width, image.height = height;
    image.mean.resize(n);
    image.variance.resize(n);
    image.sample_variance.resize(n);
    image.samples = std::move(samples);
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        const double value = planes[c][i], variance = planes[3 + c][i], sample_variance = planes[6 + c][i];
        if (!std::isfinite(value) || !(variance >= 0) || !(sample_variance >= 0))
          throw std::runtime_error("pixel (" + std::to_string(i % width) + ", " + std::to_string(i / width) + ") of " +
                                   colour_names[c] + " is not a finite value with non-negative variances");
        const double ulp = half[c] ? std::abs(value) * 0x1p-10 : 0.0;
        image.mean[i][c] = value;
        image.variance[i][c] = variance + ulp * ulp / 12;
        image.sample_variance[i][c] = sample_variance;
      }
    return image;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read: " + e.what());
  }
}

void write_float_exr(const std::string& path, int width, int height, const std::vector<std::string>& names,
                     const std::vector<std::vector<float>>& planes) {
  Imf::Header header(width, height);
  Imf::FrameBuffer frame;
  for (size_t k = 0; k < names.size(); ++k) {
    header.channels().insert(names[k], Imf::Channel(Imf::FLOAT));
    frame.insert(names[k], Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(planes[k].data())),
                                      sizeof(float), sizeof(float) * size_t(width)));
  }
  write_exr_atomically(path, header, frame);
}

}  // namespace pmj
