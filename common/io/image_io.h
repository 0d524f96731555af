#pragma once
// Image files through OpenImageIO: EXR, PNG, TIFF, JPEG and whatever else it reads. Pixels are
// float, row-major [height][width][channels]. Writes are atomic (common/io/atomic_file.h).
#include <string>
#include <vector>

#include "common/io/atomic_file.h"

namespace lwir::io {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> pixels;
  float& at(int y, int x, int c = 0) { return pixels[(std::size_t(y) * width + x) * channels + c]; }
  float at(int y, int x, int c = 0) const {
    return pixels[(std::size_t(y) * width + x) * channels + c];
  }
};

// Stored sample type. Integer formats map [0, 1] to the full integer range (OpenImageIO's rule).
enum class SampleFormat { uint8, uint16, half, float32 };

// Reads any format OpenImageIO knows, converted to float (integers scaled to [0, 1]); at most
// `max_channels` channels when > 0 (e.g. 1 for KAIST's grey LWIR frames stored as RGB). 8-bit
// files are decoded as bytes and converted here, which is faster than OpenImageIO's float path.
Image read_image(const std::string& path, int max_channels = 0);
void write_image(const std::string& path, const Image& image, SampleFormat format,
                 Durability durability = Durability::fsync);

// An 8-bit grey preview from values mapped linearly: low -> 0, high -> 255, clamped.
Image grey_image(const std::vector<float>& values, int width, int height, float low, float high);
// Each pixel repeated factor x factor times (for viewing small arrays).
Image upscale_nearest(const Image& image, int factor);

}  // namespace lwir::io
