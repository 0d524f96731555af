#pragma once
// Synthetic raw bolometer frames for the demo and the tests (`sensor-sim`): the binned sensor
// image y = F x + noise spread evenly over each cell's pixels, seen through a fixed pattern of
// per-pixel gain and offset (and dead pixels), plus the two flat-field stacks that a two-point NUC
// needs. Raw values are in counts: raw_p = offset_p + gain_p * counts_per_unit * E_p + noise,
// with E_p the pixel's share (1 / binning^2) of its cell's value. Outside the active area E_p is
// the cold flat level.
#include <cstdint>
#include <string>
#include <vector>

#include "common/bolometer/raw_frames.h"
#include "common/config/config_node.h"

namespace lwir::bolometer {

// The `flat_field` section: the levels, in binned-cell units, that the cold and hot flat-field
// frames represent (read by sensor-sim to simulate them and by reconstruct to correct with them).
struct FlatFieldLevels {
  double cold_level = 0.0;
  double hot_level = 1.0;
};
FlatFieldLevels parse_flat_field_config(config::ConfigNode& node);

// The `sensor_sim` section.
struct SensorSimConfig {
  int test_scenes = 8;
  std::string kaist_root = "../shared/kaist-sample";  // LWIR frames joining the scenes
  bool raw = true;                                    // also simulate raw frames and flats
  int flat_frames = 16;                               // per temperature
  double counts_per_unit = 100.0;                     // counts per unit of pixel irradiance
  double gain_sigma = 0.05;                           // relative spread of pixel gains
  double offset_counts = 8000, offset_sigma_counts = 400;
  double dead_pixel_fraction = 0.001;
  bool lace_target = false;  // append the misalignment study's lace (recon::lace_target) as "lace"
};
SensorSimConfig parse_sensor_sim_config(config::ConfigNode& node);

struct RawPattern {
  std::vector<float> gain, offset;  // [height][width]
};
RawPattern make_raw_pattern(const RawLayout& layout, const SensorSimConfig& config,
                            std::uint64_t seed);

// One raw frame from binned cell values (noiseless); per-pixel Gaussian noise of sigma_cell /
// binning (cell units) keeps the binned noise at sigma_cell.
std::vector<float> simulate_raw_frame(const RawLayout& layout, const RawPattern& pattern,
                                      const SensorSimConfig& config,
                                      const std::vector<double>& cells, double outside_level,
                                      double sigma_cell, std::uint64_t seed);

// A flat-field stack: `frames` raw frames of a uniform scene at `level` (cell units, also
// outside the active area), frame k drawn with seed first_seed + k; [frames][height][width].
std::vector<float> simulate_flat_stack(const RawLayout& layout, const RawPattern& pattern,
                                       const SensorSimConfig& config, double level,
                                       double sigma_cell, std::uint64_t frames,
                                       std::uint64_t first_seed);

}  // namespace lwir::bolometer
