#pragma once
// The `simulation` section: how kirchhoff-sim propagates and samples (docs/config.md), and how
// the simulated camera was assembled. Parsed once, read by the plan, the stage and calibrate.
#include <optional>

#include "common/config/config_node.h"
#include "common/optics/as_built_record.h"
#include "common/optics/assembly.h"
#include "common/optics/mask_roll.h"

namespace lwir::optics {

struct SimulationConfig {
  double band_limit_deg = 0;  // 0: the widest axis-aligned angle connecting mask and sensor
  double band_taper_deg = 5;  // raised-cosine roll-off over the last degrees below the limit
  double max_sample_pitch_wavelengths = 0.5;  // sensor sampling pitch <= this x lambda
  bool solid_angle_falloff = true;            // scale columns by the direction cell's solid angle
  // Each column the mean over s x s directions spread over its direction cell (midpoints of an
  // s x s grid in tan), not the cell's centre alone: a focusing element's spot is smaller than a
  // cell, and the centre sample then aliases (a uniform scene through an f/1 lens gave the
  // paraxial 1.25x, not the etendue's 1x; docs/simulation.md, "Direction cells").
  int direction_samples = 1;
  double checkpoint_interval_s = 120;
  // How the simulated camera was assembled (optics/assembly.h; keys mask_offset_x_um,
  // mask_offset_y_um, gap_change_um, mask_roll_deg): the mask design and the direction grid stay
  // nominal.
  Assembly assembly;
  // How the rolled raster is resampled: nearest (the default; piecewise constant in the angle)
  // or bilinear (continuous in the angle: the as-built cameras of calibrate).
  RollResampling mask_roll_resampling = RollResampling::nearest;
  // An as-built camera's calibration record (`calibration`; read only when given).
  std::optional<AsBuiltRecord> as_built;
};

SimulationConfig parse_simulation_config(config::ConfigNode& node);

}  // namespace lwir::optics
