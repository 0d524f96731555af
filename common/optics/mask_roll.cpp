#include "common/optics/mask_roll.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/core/errors.h"

namespace lwir::optics {

RollResampling parse_roll_resampling(const std::string& name) {
  if (name == "nearest") return RollResampling::nearest;
  if (name == "bilinear") return RollResampling::bilinear;
  throw InternalError("roll resampling must be \"nearest\" or \"bilinear\": " + name);
}

const char* roll_resampling_name(RollResampling resampling) {
  return resampling == RollResampling::nearest ? "nearest" : "bilinear";
}

MaskRaster roll_mask(const MaskRaster& raster, double roll_deg, RollResampling resampling) {
  MaskRaster rolled = raster;
  const bool bilinear = resampling == RollResampling::bilinear && raster.thickness_um.empty();
  if (roll_deg == 0) return rolled;  // either resampling returns the input at 0
  const double angle = roll_deg * std::numbers::pi / 180;
  const double c = std::cos(angle), s = std::sin(angle);
  const int width = raster.width_px, height = raster.height_px;
  const double cx = 0.5 * width, cy = 0.5 * height;
  // The input's open fraction at pixel (x, y): its coverage if it has one, else 0/1.
  const auto open = [&](int x, int y) -> float {
    if (x < 0 || y < 0 || x >= width || y >= height) return 0.0f;
    const std::size_t pixel = std::size_t(y) * width + x;
    return raster.coverage.empty() ? float(raster.transmission[pixel]) : raster.coverage[pixel];
  };
  if (bilinear) rolled.coverage.assign(std::size_t(width) * height, 0.0f);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      // Output pixel centre, rotated by -angle into the input raster.
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      const double ix = c * dx + s * dy + cx, iy = -s * dx + c * dy + cy;
      const std::size_t out = std::size_t(y) * width + x;
      if (bilinear) {
        // Pixel centres sit at integer + 1/2: interpolate between the four around (ix, iy).
        const double u = ix - 0.5, v = iy - 0.5;
        const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
        const float fx = float(u - x0), fy = float(v - y0);
        const float value = (1 - fy) * ((1 - fx) * open(x0, y0) + fx * open(x0 + 1, y0)) +
                            fy * ((1 - fx) * open(x0, y0 + 1) + fx * open(x0 + 1, y0 + 1));
        rolled.coverage[out] = value;
        rolled.transmission[out] = value > 0 ? 1 : 0;  // where anything is open
        continue;
      }
      const int sx = int(std::floor(ix)), sy = int(std::floor(iy));
      const bool inside = sx >= 0 && sy >= 0 && sx < width && sy < height;
      const std::size_t in = std::size_t(sy) * width + sx;
      rolled.transmission[out] = inside ? raster.transmission[in] : 0;
      if (!raster.coverage.empty()) rolled.coverage[out] = inside ? raster.coverage[in] : 0;
      if (!raster.thickness_um.empty())
        rolled.thickness_um[out] = inside ? raster.thickness_um[in] : 0;
    }
  return rolled;
}

}  // namespace lwir::optics
