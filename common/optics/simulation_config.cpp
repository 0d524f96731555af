#include "common/optics/simulation_config.h"

namespace lwir::optics {

SimulationConfig parse_simulation_config(config::ConfigNode& node) {
  SimulationConfig config;
  config.band_limit_deg = node.get_number("band_limit_deg", 0, 89, 0);
  config.band_taper_deg = node.get_number("band_taper_deg", 0, 30, 5);
  config.max_sample_pitch_wavelengths =
      node.get_number("max_sample_pitch_wavelengths", 0.05, 1.0, 0.5);
  config.solid_angle_falloff = node.get_bool("solid_angle_falloff", true);
  config.checkpoint_interval_s = node.get_number("checkpoint_interval_s", 0, 1e6, 120);
  auto& assembly = config.assembly;
  assembly.offset_x_um = node.get_number("mask_offset_x_um", -1e4, 1e4, 0);
  assembly.offset_y_um = node.get_number("mask_offset_y_um", -1e4, 1e4, 0);
  assembly.gap_change_um = node.get_number("gap_change_um", -1e4, 1e4, 0);
  assembly.roll_deg = node.get_number("mask_roll_deg", -45, 45, 0);
  // Read only when given, so that the slices (and the artifacts) of configs without it stay.
  if (node.has("mask_roll_resampling"))
    config.mask_roll_resampling =
        parse_roll_resampling(node.get_string("mask_roll_resampling", {"nearest", "bilinear"}));
  if (node.has("direction_samples"))
    config.direction_samples = int(node.get_int("direction_samples", 1, 16, 1));
  if (node.has("calibration")) {
    auto record = node.child("calibration");
    config.as_built = parse_as_built_record(record);
  }
  node.finish();
  return config;
}

}  // namespace lwir::optics
