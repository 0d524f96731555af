#pragma once
// How the camera was put together (paper section 5, Fig. 9 and 10): the mask moved laterally by
// (offset_x_um, offset_y_um), the gap changed by gap_change_um and the mask rolled by roll_deg
// about the optical axis, while its design and the direction grid stay nominal. The one value
// of the assembly: the simulation section holds it (keys mask_offset_x_um, mask_offset_y_um,
// gap_change_um, mask_roll_deg), calibrate fits it, misalignment perturbs it.
#include <string>

#include "common/optics/camera_geometry.h"

namespace lwir::optics {

struct Assembly {
  double offset_x_um = 0, offset_y_um = 0, gap_change_um = 0, roll_deg = 0;
  static constexpr int size = 4;
  double& operator[](int k);
  double operator[](int k) const;
  bool operator==(const Assembly&) const = default;
};
// "offset_x_um", "offset_y_um", "gap_change_um", "roll_deg" (calibrate.parameters); the
// simulation keys they are read from: "mask_offset_x_um", "mask_offset_y_um", "gap_change_um",
// "mask_roll_deg".
const char* assembly_parameter_name(int k);
const char* assembly_simulation_key(int k);
// -1 when unknown.
int assembly_parameter_index(const std::string& name);

// Whether a gap change leaves the mask above the sensor (the rule of assembled_gap_um, for the
// config check, which also applies it to misalignment.gap_changes_um).
bool leaves_a_gap(const GeometryConfig& geometry, double gap_change_um);
// The mask-to-sensor distance of the camera of `geometry` assembled with `assembly`; a
// ConfigError naming simulation.gap_change_um when it leaves no gap. The one place the gap
// change is added.
double assembled_gap_um(const GeometryConfig& geometry, const Assembly& assembly);

}  // namespace lwir::optics
