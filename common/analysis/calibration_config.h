#pragma once
// The `calibrate` section (docs/calibration.md): what the fit of the as-built camera varies and
// how, the checks on the captured frames, and the synthetic captures of a camera perturbed by
// known amounts that the tests and the docs make (`lwir-calibrate --make-captures DIR`).
#include <array>
#include <string>
#include <vector>

#include "common/analysis/assembly_fit.h"
#include "common/config/config_node.h"
#include "common/optics/simulation_config.h"

namespace lwir::analysis {

struct SyntheticCaptures {
  Assembly truth{60, -40, 120, 0.9};  // the perturbation the frames are made with
  std::vector<std::array<double, 2>> directions_deg = {{0, 0}, {30, 30}};  // atan of the tangents
  double peak_level = 50;        // the source's brightest cell above the background (cell units)
  double background_level = 20;  // the scene behind the pinhole (cell units)
  double noise_factor = 1;       // the noise: noise_factor x noise.relative_sigma x hot level
  int frames_per_direction = 4;  // averaged by calibrate
  std::uint64_t seed = 11;
};

struct CalibrationConfig {
  std::string captures;   // a folder with captures.json; `--captures` or make CAPTURES=DIR
  std::string unit;       // names the calibrated unit; empty: the captures folder and its hash
  AssemblyFitConfig fit;  // parameters, steps, iterations, blur, correlation search
  Assembly start;         // added to the run's own simulation values
  double saturation_level = 16383;     // raw counts (a 14-bit ADC); 0: not checked
  double min_signal_to_noise = 10;     // a frame's peak over its noise, below: dark
  double min_correlation = 0.3;        // with the start geometry's column, below: no source
  double max_residual_over_noise = 3;  // the fit's rms over the frames' noise, above: refused
  SyntheticCaptures synthetic;
};

CalibrationConfig parse_calibration_config(config::ConfigNode& node);

// The simulation section with a fitted (or perturbed) assembly set, its roll resampled
// continuously (what a fit of the roll needs: nearest-pixel resampling is piecewise constant).
void set_fitted_assembly(optics::SimulationConfig& simulation, const Assembly& assembly);

}  // namespace lwir::analysis
