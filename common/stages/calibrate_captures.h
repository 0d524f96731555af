#pragma once
// Synthetic captures for calibrate (`lwir-calibrate --make-captures DIR`): the run's camera
// perturbed by calibrate.synthetic.truth (with the continuous roll), one point source per listed
// direction at peak_level above a uniform background, through the bolometer's raw-frame model
// (sensor_sim: fixed pattern, dead pixels; the noise noise_factor x noise.relative_sigma x the
// hot flat level per cell), frames_per_direction frames each, the cold and hot flats, and
// captures.json with the truth. What the tests and docs/calibration.md fit.
#include <filesystem>

#include "common/cli/stage_main.h"

namespace lwir::stages {

void make_synthetic_captures(cli::StageContext& context, const std::filesystem::path& directory);

}  // namespace lwir::stages
