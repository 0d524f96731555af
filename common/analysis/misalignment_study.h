#pragma once
// Misalignment tolerance (paper Fig. 9, 10): imaging matrices of the camera assembled with a
// lateral mask shift dX, a gap change dZ or a roll dtheta, computed by the kirchhoff-sim
// simulator itself; a lace-like thermal target in front of a uniform hot background imaged
// through each with the sensor noise and reconstructed with the nominal U*; CW-SSIM against the
// nominal camera's reconstruction; the tolerance where CW-SSIM first falls below 0.9.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/config/config_node.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/mask_artifact.h"
#include "common/optics/spectrum.h"
#include "common/recon/ustar.h"

namespace lwir::analysis {

// The `misalignment` section.
struct MisalignmentConfig {
  std::vector<double> offsets_um = {0, 25, 50, 100, 150, 200};
  std::vector<double> gap_changes_um = {0, 50, 100, 150, 200, 300};
  std::vector<double> rolls_deg = {0, 0.5, 1, 1.5, 2, 3};
  double tolerance_level = 0.9;
  int target_width = 0, target_height = 0;  // the lace's patch of directions; 0: the whole grid
};
MisalignmentConfig parse_misalignment_config(config::ConfigNode& node);

// The lace's patch: target_width x target_height directions centred on the grid (the whole grid
// when 0), row-major; a ConfigError naming `config_file` when it does not fit.
struct TargetPatch {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<std::uint64_t> directions;
};
TargetPatch centred_patch(const MisalignmentConfig& config, int width, int height,
                          const std::string& config_file);

struct ToleranceCurve {
  std::string parameter;  // "offset_um", "gap_change_um", "roll_deg"
  std::vector<double> values, cw_ssim;
  double tolerance = 0;  // first value where cw_ssim < level (interpolated); 0: never
};

// First `values` crossing of `level` going down, linearly interpolated (0 if none).
double first_crossing_below(const std::vector<double>& values, const std::vector<double>& scores,
                            double level);

}  // namespace lwir::analysis
