#pragma once
// Raw bolometer frames and the binned sensor cells of the imaging model: the active area of
// r x s cells of binning x binning pixels sits centred on the raw frame (offset rounded down),
// and a cell's value is the sum of its pixels (docs/reconstruction.md, "Raw frames").
#include <cstddef>

#include "common/optics/camera_geometry.h"

namespace lwir::bolometer {

struct RawLayout {
  int raw_width = 0, raw_height = 0;  // bolometer pixels
  int binning = 1;
  int cells_x = 0, cells_y = 0;      // r, s
  int crop_x_px = 0, crop_y_px = 0;  // first raw pixel of the active area

  std::size_t raw_size() const { return std::size_t(raw_width) * raw_height; }
  std::size_t cell_count() const { return std::size_t(cells_x) * cells_y; }
  // Whether raw pixel (x, y) lies in the active area, and the cell it belongs to.
  bool in_active_area(int x, int y) const;
  std::size_t cell_of(int x, int y) const;
};

// Throws ConfigError when the active area does not fit the raw frame.
RawLayout raw_layout(const optics::GeometryConfig& geometry, int cells_x, int cells_y);

// cells[cy][cx] = sum of the binning x binning raw pixels of that cell (raw: [height][width]).
void bin_active_area(const RawLayout& layout, const float* raw, float* cells);

}  // namespace lwir::bolometer
