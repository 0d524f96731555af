#include "common/io/image_io.h"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "common/core/errors.h"
#include "common/io/atomic_file.h"

namespace lwir::io {

Image read_image(const std::string& path, int max_channels) {
  auto input = OIIO::ImageInput::open(path);
  if (!input) throw RuntimeError(fmt::format("{}: cannot read image: {}", path, OIIO::geterror()));
  const OIIO::ImageSpec& spec = input->spec();
  Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = max_channels > 0 ? std::min(max_channels, spec.nchannels) : spec.nchannels;
  const std::size_t count = std::size_t(image.width) * image.height * image.channels;
  image.pixels.resize(count);
  bool ok = false;
  if (spec.format == OIIO::TypeDesc::UINT8) {
    std::vector<unsigned char> bytes(count);
    ok = input->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::UINT8, bytes.data());
    for (std::size_t k = 0; k < count; ++k) image.pixels[k] = float(bytes[k]) * (1.0f / 255.0f);
  } else {
    ok = input->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::FLOAT, image.pixels.data());
  }
  if (!ok) throw RuntimeError(fmt::format("{}: cannot decode image: {}", path, input->geterror()));
  input->close();
  return image;
}

void write_image(const std::string& path, const Image& image, SampleFormat format,
                 Durability durability) {
  if (image.pixels.size() != std::size_t(image.width) * image.height * image.channels)
    throw RuntimeError(path + ": image buffer does not match its size");
  AtomicFile atomic(path, durability);
  const std::string temporary = atomic.temporary_path().string();
  auto output = OIIO::ImageOutput::create(temporary);
  if (!output)
    throw RuntimeError(fmt::format("{}: no writer for this format: {}", path, OIIO::geterror()));
  OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT;
  switch (format) {
    case SampleFormat::uint8:
      type = OIIO::TypeDesc::UINT8;
      break;
    case SampleFormat::uint16:
      type = OIIO::TypeDesc::UINT16;
      break;
    case SampleFormat::half:
      type = OIIO::TypeDesc::HALF;
      break;
    case SampleFormat::float32:
      type = OIIO::TypeDesc::FLOAT;
      break;
  }
  OIIO::ImageSpec spec(image.width, image.height, image.channels, type);
  if (!output->open(temporary, spec) ||
      !output->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()) || !output->close())
    throw RuntimeError(fmt::format("{}: cannot write image: {}", path, output->geterror()));
  atomic.commit();
}

Image grey_image(const std::vector<float>& values, int width, int height, float low, float high) {
  Image image{width, height, 1, std::vector<float>(values.size())};
  const float span = high > low ? high - low : 1.0f;
  for (std::size_t i = 0; i < values.size(); ++i)
    image.pixels[i] = std::clamp((values[i] - low) / span, 0.0f, 1.0f);
  return image;
}

Image upscale_nearest(const Image& image, int factor) {
  Image large{image.width * factor, image.height * factor, image.channels, {}};
  large.pixels.resize(std::size_t(large.width) * large.height * large.channels);
  for (int y = 0; y < large.height; ++y)
    for (int x = 0; x < large.width; ++x)
      for (int c = 0; c < image.channels; ++c)
        large.at(y, x, c) = image.at(y / factor, x / factor, c);
  return large;
}

}  // namespace lwir::io
