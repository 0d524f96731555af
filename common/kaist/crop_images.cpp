#include "common/kaist/crop_images.h"

#include <cmath>

#include "common/recon/image_quality.h"

namespace lwir::kaist {

std::vector<double> crop_channel(const io::Image& image, int channel, const CropRegion& crop,
                                 int out_width, int out_height) {
  const int left = int(std::lround(crop.left)), top = int(std::lround(crop.top));
  const int width = int(std::lround(crop.width)), height = int(std::lround(crop.height));
  std::vector<double> values(std::size_t(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      values[std::size_t(y) * width + x] = image.at(top + y, left + x, channel);
  return recon::resize_area(values, width, height, out_width, out_height);
}

}  // namespace lwir::kaist
