#include "common/bolometer/raw_simulation.h"

#include <random>

namespace lwir::bolometer {

FlatFieldLevels parse_flat_field_config(config::ConfigNode& node) {
  FlatFieldLevels levels;
  levels.cold_level = node.get_number("cold_level", -1e12, 1e12, 0.0);
  levels.hot_level = node.get_number("hot_level", -1e12, 1e12, 1.0);
  if (!(levels.hot_level > levels.cold_level)) node.fail("hot_level", "must be above cold_level");
  node.finish();
  return levels;
}

SensorSimConfig parse_sensor_sim_config(config::ConfigNode& node) {
  SensorSimConfig config;
  config.test_scenes = static_cast<int>(node.get_int("test_scenes", 0, 10000, 8));
  config.kaist_root = node.get_string("kaist_root", {}, "../shared/kaist-sample");
  config.raw = node.get_bool("raw", true);
  config.flat_frames = static_cast<int>(node.get_int("flat_frames", 1, 10000, 16));
  config.counts_per_unit = node.get_number("counts_per_unit", 1e-6, 1e9, 100.0);
  config.gain_sigma = node.get_number("gain_sigma", 0.0, 0.5, 0.05);
  config.offset_counts = node.get_number("offset_counts", -1e9, 1e9, 8000.0);
  config.offset_sigma_counts = node.get_number("offset_sigma_counts", 0.0, 1e9, 400.0);
  config.dead_pixel_fraction = node.get_number("dead_pixel_fraction", 0.0, 0.5, 0.001);
  // Read only when given, so that the slices (and the artifacts) of configs without it stay.
  if (node.has("lace_target")) config.lace_target = node.get_bool("lace_target", false);
  node.finish();
  return config;
}

RawPattern make_raw_pattern(const RawLayout& layout, const SensorSimConfig& config,
                            std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RawPattern pattern;
  pattern.gain.resize(layout.raw_size());
  pattern.offset.resize(layout.raw_size());
  for (std::size_t p = 0; p < layout.raw_size(); ++p) {
    // Column structure as well as pixel noise, as in real microbolometer readouts.
    const std::size_t column = p % std::size_t(layout.raw_width);
    const double column_term = 0.5 * std::sin(0.37 * double(column));
    pattern.gain[p] = float(1.0 + config.gain_sigma * (normal(random) + column_term));
    pattern.offset[p] =
        float(config.offset_counts + config.offset_sigma_counts * (normal(random) + column_term));
    if (unit(random) < config.dead_pixel_fraction) pattern.gain[p] = 0.0f;
  }
  return pattern;
}

std::vector<float> simulate_raw_frame(const RawLayout& layout, const RawPattern& pattern,
                                      const SensorSimConfig& config,
                                      const std::vector<double>& cells, double outside_level,
                                      double sigma_cell, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, sigma_cell / layout.binning);
  const double share = 1.0 / (double(layout.binning) * layout.binning);
  std::vector<float> raw(layout.raw_size());
  for (int y = 0; y < layout.raw_height; ++y)
    for (int x = 0; x < layout.raw_width; ++x) {
      const std::size_t p = std::size_t(y) * layout.raw_width + x;
      const double cell = layout.in_active_area(x, y) ? cells[layout.cell_of(x, y)] : outside_level;
      const double irradiance = cell * share + (sigma_cell > 0 ? normal(random) : 0.0);
      raw[p] = float(pattern.offset[p] + pattern.gain[p] * config.counts_per_unit * irradiance);
    }
  return raw;
}

std::vector<float> simulate_flat_stack(const RawLayout& layout, const RawPattern& pattern,
                                       const SensorSimConfig& config, double level,
                                       double sigma_cell, std::uint64_t frames,
                                       std::uint64_t first_seed) {
  const std::vector<double> uniform(layout.cell_count(), level);
  std::vector<float> stack;
  stack.reserve(frames * layout.raw_size());
  for (std::uint64_t k = 0; k < frames; ++k) {
    const auto frame =
        simulate_raw_frame(layout, pattern, config, uniform, level, sigma_cell, first_seed + k);
    stack.insert(stack.end(), frame.begin(), frame.end());
  }
  return stack;
}

}  // namespace lwir::bolometer
