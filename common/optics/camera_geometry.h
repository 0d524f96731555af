#pragma once
// The `geometry` config section and what follows from it: sensor cells, the mosaic mask above
// them, the direction grid, and each mosaic cell's range of meaningful incoming directions
// (paper Fig. 3). Lengths in micrometres. Coordinates: origin on the optical axis, x along the
// pattern's width (column index), y along its height (row index); the mask plane is z = 0 and the
// sensor plane z = mask_distance_um, with light travelling towards +z.
#include <array>

#include "common/config/config_node.h"

namespace lwir::optics {

struct GeometryConfig {
  double pixel_pitch_um = 17.0;
  int binning = 3;
  int sensor_width_px = 384;  // raw bolometer frame
  int sensor_height_px = 288;
  double mask_distance_um = 3200.0;
  double design_wavelength_um = 10.0;
  int max_zones = 3;
  double raster_pitch_um = 1.0;

  double cell_pitch_um() const { return pixel_pitch_um * binning; }
};

GeometryConfig parse_geometry_config(config::ConfigNode& node);

// A closed interval of direction tangents along one axis.
struct TangentRange {
  double low = 0.0;
  double high = 0.0;
  double mean() const { return 0.5 * (low + high); }
};

// The camera: r x s sensor cells under a (2r-1) x (2s-1) mosaic (docs/conventions.md).
class CameraGeometry {
 public:
  CameraGeometry(const GeometryConfig& config, int width_cells, int height_cells);

  const GeometryConfig& config() const { return config_; }
  int width_cells() const { return width_; }
  int height_cells() const { return height_; }
  double cell_pitch_um() const { return config_.cell_pitch_um(); }
  double mask_width_um() const { return (2 * width_ - 1) * cell_pitch_um(); }
  double mask_height_um() const { return (2 * height_ - 1) * cell_pitch_um(); }
  // The mask raster at raster_pitch_um: whole pixels nearest the mask's width and height.
  int mask_raster_width_px() const;
  int mask_raster_height_px() const;

  // Centre of mosaic cell (mx, my) on the mask plane.
  std::array<double, 2> mosaic_cell_centre_um(int mx, int my) const;
  // Centre of sensor cell (px, py) on the sensor plane.
  std::array<double, 2> sensor_cell_centre_um(int px, int py) const;
  // Direction-grid index -> tangent of the propagation direction (x or y): a shadow shift of
  // (index - (n-1)/2) cells over the mask distance.
  double direction_tangent_x(double index) const;
  double direction_tangent_y(double index) const;
  // Horizontal and vertical field of view (full angles, degrees) of the direction grid.
  double horizontal_fov_deg() const;
  double vertical_fov_deg() const;

  // Meaningful propagation tangents through mosaic cell (mx, my): grid directions under which the
  // cell projects onto a sensor cell, i.e. index ix in [r-1-mx, 2r-2-mx] intersected with [0, r).
  TangentRange meaningful_tangents_x(int mx) const;
  TangentRange meaningful_tangents_y(int my) const;

 private:
  GeometryConfig config_;
  int width_;
  int height_;
};

}  // namespace lwir::optics
