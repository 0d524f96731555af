#include "common/analysis/calibration_config.h"

#include <fmt/format.h>

namespace lwir::analysis {

namespace {

Assembly parse_assembly(config::ConfigNode& node, const Assembly& defaults, double min_step) {
  Assembly assembly = defaults;
  const double limits[] = {1e4, 1e4, 1e4, 45};
  for (int k = 0; k < Assembly::size; ++k)
    assembly[k] = node.get_number(assembly_parameter_name(k), min_step > 0 ? min_step : -limits[k],
                                  limits[k], defaults[k]);
  node.finish();
  return assembly;
}

}  // namespace

CalibrationConfig parse_calibration_config(config::ConfigNode& node) {
  CalibrationConfig config;
  config.captures = node.get_string("captures", {}, "");
  // Read only when given, so that the slices of configs without it stay.
  if (node.has("unit")) config.unit = node.get_string("unit");
  if (node.has("parameters")) {
    config.fit.parameters.clear();
    for (const auto& name : node.get_string_array("parameters", 1, Assembly::size)) {
      const int k = assembly_parameter_index(name);
      if (k < 0)
        node.fail("parameters", fmt::format("unknown parameter \"{}\" (offset_x_um, offset_y_um, "
                                            "gap_change_um, roll_deg)",
                                            name));
      for (int seen : config.fit.parameters)
        if (seen == k) node.fail("parameters", fmt::format("\"{}\" is given twice", name));
      config.fit.parameters.push_back(k);
    }
  }
  if (node.has("steps")) {
    auto steps = node.child("steps");
    config.fit.steps = parse_assembly(steps, config.fit.steps, 1e-6);
  }
  if (node.has("start")) {
    auto start = node.child("start");
    config.start = parse_assembly(start, {}, 0);
  }
  config.fit.max_iterations = int(node.get_int("max_iterations", 1, 10000, 40));
  config.fit.tolerance = node.get_number("tolerance", 1e-12, 0.1, 1e-6);
  config.fit.blur_cells = node.get_number("blur_cells", 0, 20, 1.0);
  config.fit.max_shift_cells = int(node.get_int("max_shift_cells", 0, 64, 4));
  config.saturation_level = node.get_number("saturation_level", 0, 1e12, 16383);
  config.min_signal_to_noise = node.get_number("min_signal_to_noise", 0, 1e6, 10);
  config.min_correlation = node.get_number("min_correlation", 0, 1, 0.3);
  config.max_residual_over_noise = node.get_number("max_residual_over_noise", 1, 1e6, 3);
  if (node.has("synthetic")) {
    auto synthetic = node.child("synthetic");
    auto& s = config.synthetic;
    if (synthetic.has("truth")) {
      auto truth = synthetic.child("truth");
      s.truth = parse_assembly(truth, {}, 0);
    }
    if (synthetic.has("directions_deg")) {
      const auto flat = synthetic.get_number_array("directions_deg", -80, 80, 2, 128);
      if (flat.size() % 2)
        synthetic.fail("directions_deg", "needs pairs (x, y) of angles in degrees");
      s.directions_deg.clear();
      for (std::size_t k = 0; k < flat.size(); k += 2)
        s.directions_deg.push_back({flat[k], flat[k + 1]});
    }
    s.peak_level = synthetic.get_number("peak_level", 1e-6, 1e9, s.peak_level);
    s.background_level = synthetic.get_number("background_level", 0, 1e9, s.background_level);
    s.noise_factor = synthetic.get_number("noise_factor", 0, 1e4, s.noise_factor);
    s.frames_per_direction =
        int(synthetic.get_int("frames_per_direction", 1, 4096, s.frames_per_direction));
    s.seed = std::uint64_t(synthetic.get_int("seed", 0, 1ll << 40, std::int64_t(s.seed)));
    synthetic.finish();
  }
  node.finish();
  return config;
}

void set_fitted_assembly(optics::SimulationConfig& s, const Assembly& a) {
  s.assembly = a;
  s.mask_roll_resampling = optics::RollResampling::bilinear;
}

}  // namespace lwir::analysis
