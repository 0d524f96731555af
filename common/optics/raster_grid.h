#pragma once
// The mask raster's pixel grid in mask coordinates and axis-aligned pixel boxes on it, for the
// mask designers (mask_design.cpp, zone_plate_layout.cpp).
#include <algorithm>
#include <cmath>

namespace lwir::optics {

struct RasterGrid {
  int width = 0, height = 0;
  double pitch = 0, left = 0, top = 0;  // mask coordinates of the raster's outer corner
  double x(int ix) const { return left + (ix + 0.5) * pitch; }
  double y(int iy) const { return top + (iy + 0.5) * pitch; }
  double pixel_area() const { return pitch * pitch; }
};

struct PixelBox {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // half-open
  bool intersects_rows(int row0, int row1) const { return y0 < row1 && row0 < y1; }
};

inline PixelBox box_of(const RasterGrid& raster, double xmin, double xmax, double ymin,
                       double ymax) {
  const auto first = [&](double v, double origin) {
    return static_cast<int>(std::ceil((v - origin) / raster.pitch - 0.5));
  };
  const auto last = [&](double v, double origin) {
    return static_cast<int>(std::floor((v - origin) / raster.pitch - 0.5)) + 1;
  };
  PixelBox box;
  box.x0 = std::clamp(first(xmin, raster.left), 0, raster.width);
  box.x1 = std::clamp(last(xmax, raster.left), 0, raster.width);
  box.y0 = std::clamp(first(ymin, raster.top), 0, raster.height);
  box.y1 = std::clamp(last(ymax, raster.top), 0, raster.height);
  return box;
}

}  // namespace lwir::optics
