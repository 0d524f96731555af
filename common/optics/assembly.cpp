#include "common/optics/assembly.h"

#include <fmt/format.h>

#include "common/core/errors.h"

namespace lwir::optics {
namespace {

constexpr const char* kNames[] = {"offset_x_um", "offset_y_um", "gap_change_um", "roll_deg"};
constexpr const char* kKeys[] = {"mask_offset_x_um", "mask_offset_y_um", "gap_change_um",
                                 "mask_roll_deg"};

}  // namespace

double& Assembly::operator[](int k) {
  switch (k) {
    case 0:
      return offset_x_um;
    case 1:
      return offset_y_um;
    case 2:
      return gap_change_um;
    case 3:
      return roll_deg;
  }
  throw InternalError("assembly parameter index");
}

double Assembly::operator[](int k) const {
  return const_cast<Assembly&>(*this)[k];
}

const char* assembly_parameter_name(int k) {
  return kNames[k];
}
const char* assembly_simulation_key(int k) {
  return kKeys[k];
}
int assembly_parameter_index(const std::string& name) {
  for (int k = 0; k < Assembly::size; ++k)
    if (name == kNames[k]) return k;
  return -1;
}

bool leaves_a_gap(const GeometryConfig& geometry, double gap_change_um) {
  return geometry.mask_distance_um + gap_change_um > 0;
}

double assembled_gap_um(const GeometryConfig& geometry, const Assembly& assembly) {
  if (!leaves_a_gap(geometry, assembly.gap_change_um))
    throw ConfigError(
        fmt::format("simulation.gap_change_um: {} um leaves no gap (geometry.mask_distance_um is "
                    "{} um)",
                    assembly.gap_change_um, geometry.mask_distance_um));
  return geometry.mask_distance_um + assembly.gap_change_um;
}

}  // namespace lwir::optics
