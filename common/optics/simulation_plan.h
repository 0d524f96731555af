#pragma once
// What the simulator derives from the configs before it reads any mask data: the propagated
// band, the period of the mask's copies, the spectral nodes and samples, the direction range.
#include <vector>

#include "common/optics/camera_geometry.h"
#include "common/optics/simulation_config.h"
#include "common/optics/spectrum.h"

namespace lwir::optics {

// Everything derived from the configs before any mask data is read.
struct SimulationPlan {
  double band_sin = 0;         // propagated: |g| lambda < band_sin
  double taper_start_sin = 0;  // full weight below, raised-cosine roll-off to zero at band_sin
  int period_cells_x = 0, period_cells_y = 0;
  double period_x_um = 0, period_y_um = 0;
  std::vector<double> wavelengths_um, weights;
  std::vector<int> samples_per_pixel;  // per wavelength
  double max_direction_sin_x = 0, max_direction_sin_y = 0;
  double mask_offset_x_um = 0, mask_offset_y_um = 0;          // the mask's lateral misalignment
  int direction_samples = 1;                                  // per axis, per direction cell
  double direction_step_tan_x = 0, direction_step_tan_y = 0;  // the direction grid's steps
};

// `geometry`: the nominal camera (its direction grid); the band and period follow the assembled
// gap, mask_distance_um + config.gap_change_um.
SimulationPlan plan_simulation(const CameraGeometry& geometry, const SimulationConfig& config,
                               const SpectralNodes& spectral);

}  // namespace lwir::optics
