#include "common/bolometer/raw_frames.h"

#include <fmt/format.h>

#include "common/core/errors.h"

namespace lwir::bolometer {

bool RawLayout::in_active_area(int x, int y) const {
  return x >= crop_x_px && x < crop_x_px + cells_x * binning && y >= crop_y_px &&
         y < crop_y_px + cells_y * binning;
}

std::size_t RawLayout::cell_of(int x, int y) const {
  return std::size_t((y - crop_y_px) / binning) * cells_x + std::size_t((x - crop_x_px) / binning);
}

RawLayout raw_layout(const optics::GeometryConfig& geometry, int cells_x, int cells_y) {
  RawLayout layout;
  layout.raw_width = geometry.sensor_width_px;
  layout.raw_height = geometry.sensor_height_px;
  layout.binning = geometry.binning;
  layout.cells_x = cells_x;
  layout.cells_y = cells_y;
  const int active_width = cells_x * geometry.binning, active_height = cells_y * geometry.binning;
  if (active_width > layout.raw_width || active_height > layout.raw_height)
    throw ConfigError(fmt::format(
        "geometry: the active area of {}x{} cells binned {}x{} ({}x{} px) exceeds the {}x{} "
        "sensor",
        cells_x, cells_y, geometry.binning, geometry.binning, active_width, active_height,
        layout.raw_width, layout.raw_height));
  layout.crop_x_px = (layout.raw_width - active_width) / 2;
  layout.crop_y_px = (layout.raw_height - active_height) / 2;
  return layout;
}

void bin_active_area(const RawLayout& layout, const float* raw, float* cells) {
  const int b = layout.binning;
  for (int cy = 0; cy < layout.cells_y; ++cy)
    for (int cx = 0; cx < layout.cells_x; ++cx) {
      double sum = 0;
      for (int dy = 0; dy < b; ++dy) {
        const float* row = raw + std::size_t(layout.crop_y_px + cy * b + dy) * layout.raw_width +
                           layout.crop_x_px + cx * b;
        for (int dx = 0; dx < b; ++dx) sum += row[dx];
      }
      cells[std::size_t(cy) * layout.cells_x + cx] = float(sum);
    }
}

}  // namespace lwir::bolometer
