#include "common/optics/camera_geometry.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/core/errors.h"

namespace lwir::optics {

GeometryConfig parse_geometry_config(config::ConfigNode& node) {
  GeometryConfig config;
  config.pixel_pitch_um = node.get_number("pixel_pitch_um", 1.0, 1000.0, 17.0);
  config.binning = static_cast<int>(node.get_int("binning", 1, 16, 3));
  config.sensor_width_px = static_cast<int>(node.get_int("sensor_width_px", 1, 1 << 16, 384));
  config.sensor_height_px = static_cast<int>(node.get_int("sensor_height_px", 1, 1 << 16, 288));
  config.mask_distance_um = node.get_number("mask_distance_um", 10.0, 1e6);
  config.design_wavelength_um = node.get_number("design_wavelength_um", 0.1, 100.0, 10.0);
  config.max_zones = static_cast<int>(node.get_int("max_zones", 1, 50, 3));
  config.raster_pitch_um = node.get_number("raster_pitch_um", 0.05, 2.0, 1.0);
  node.finish();

  const double cell = config.cell_pitch_um();
  const double cells_per_raster = cell / config.raster_pitch_um;
  if (std::abs(cells_per_raster - std::round(cells_per_raster)) > 1e-9 * cells_per_raster)
    node.fail("raster_pitch_um",
              fmt::format("{} um does not divide the cell pitch {} um (pixel_pitch_um x binning) "
                          "into whole raster pixels",
                          config.raster_pitch_um, cell));
  // The outermost zone of an on-axis plate is the narrowest feature; the raster must resolve it.
  const double f = config.mask_distance_um, lambda = config.design_wavelength_um;
  const int n = config.max_zones;
  const auto radius = [&](int zone) {
    return std::sqrt(zone * lambda * f + zone * zone * lambda * lambda / 4);
  };
  const double outer_zone_um = radius(n) - radius(n - 1);
  if (config.raster_pitch_um > outer_zone_um / 4)
    node.fail(
        "raster_pitch_um",
        fmt::format("{} um is too coarse for the outermost zone ({:.3g} um wide at "
                    "mask_distance_um = {} and design_wavelength_um = {}); use at most {:.3g}",
                    config.raster_pitch_um, outer_zone_um, f, lambda, outer_zone_um / 4));
  if (outer_zone_um < lambda)
    node.fail("max_zones", fmt::format("{} zones make the outer zone {:.3g} um wide, narrower than "
                                       "the design wavelength {} um",
                                       n, outer_zone_um, lambda));
  return config;
}

CameraGeometry::CameraGeometry(const GeometryConfig& config, int width_cells, int height_cells)
    : config_(config), width_(width_cells), height_(height_cells) {
  if (width_ < 2 || height_ < 2) throw InternalError("camera needs at least 2x2 cells");
}

int CameraGeometry::mask_raster_width_px() const {
  return static_cast<int>(std::lround(mask_width_um() / config_.raster_pitch_um));
}

int CameraGeometry::mask_raster_height_px() const {
  return static_cast<int>(std::lround(mask_height_um() / config_.raster_pitch_um));
}

std::array<double, 2> CameraGeometry::mosaic_cell_centre_um(int mx, int my) const {
  return {(mx - (width_ - 1)) * cell_pitch_um(), (my - (height_ - 1)) * cell_pitch_um()};
}

std::array<double, 2> CameraGeometry::sensor_cell_centre_um(int px, int py) const {
  return {(px - 0.5 * (width_ - 1)) * cell_pitch_um(),
          (py - 0.5 * (height_ - 1)) * cell_pitch_um()};
}

double CameraGeometry::direction_tangent_x(double index) const {
  return (index - 0.5 * (width_ - 1)) * cell_pitch_um() / config_.mask_distance_um;
}

double CameraGeometry::direction_tangent_y(double index) const {
  return (index - 0.5 * (height_ - 1)) * cell_pitch_um() / config_.mask_distance_um;
}

double CameraGeometry::horizontal_fov_deg() const {
  return 2 * std::atan(direction_tangent_x(width_ - 1)) * 180 / std::numbers::pi;
}

double CameraGeometry::vertical_fov_deg() const {
  return 2 * std::atan(direction_tangent_y(height_ - 1)) * 180 / std::numbers::pi;
}

namespace {
std::pair<int, int> meaningful_index_range(int mosaic_index, int cells) {
  const int low = std::max(0, cells - 1 - mosaic_index);
  const int high = std::min(cells - 1, 2 * cells - 2 - mosaic_index);
  return {low, high};
}
}  // namespace

TangentRange CameraGeometry::meaningful_tangents_x(int mx) const {
  const auto [low, high] = meaningful_index_range(mx, width_);
  return {direction_tangent_x(low), direction_tangent_x(high)};
}

TangentRange CameraGeometry::meaningful_tangents_y(int my) const {
  const auto [low, high] = meaningful_index_range(my, height_);
  return {direction_tangent_y(low), direction_tangent_y(high)};
}

}  // namespace lwir::optics
