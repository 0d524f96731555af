#pragma once
// sensor.h5 (docs/artifacts.md), the artifact of stage `sensor-sim`: the scenes, their binned
// sensor images y = F x + n and, optionally, raw bolometer frames with two flat stacks; the one
// writer and reader, below the stages that read it (reconstruct).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/bolometer/raw_frames.h"
#include "common/io/artifact.h"
#include "common/recon/temperature_scores.h"

namespace lwir::schemas {

// sensor.h5's datasets, by name, for the frame sources that read them (reconstruct's defaults).
namespace sensor_dataset {
inline constexpr const char* truth = "/truth";
inline constexpr const char* sensor = "/sensor";
inline constexpr const char* raw = "/raw";
inline constexpr const char* flat_cold = "/flat_cold";
inline constexpr const char* flat_hot = "/flat_hot";
}  // namespace sensor_dataset

// Raw bolometer frames of the scenes, the two flat-field stacks and the fixed pattern behind them.
struct RawSensorFrames {
  bolometer::RawLayout layout;
  std::uint64_t flat_frames = 0;
  std::vector<float> raw;                  // [scenes][raw_height][raw_width]
  std::vector<float> flat_cold, flat_hot;  // [flat_frames][raw_height][raw_width]
  std::vector<float> gain, offset;         // [raw_height][raw_width]: the simulated pattern
};

struct SensorArtifact {
  int cells_x = 0, cells_y = 0;
  std::vector<std::string> scene_names;
  std::vector<float> truth, sensor;  // [scenes][cells_y][cells_x]: the scene and y = F x + n
  double noise_sigma = 0, full_scale = 0;
  // What the truth's scene values are in kelvin (attribute `scene_kelvin`); absent in a
  // sensor.h5 written before it was recorded.
  std::optional<recon::TemperatureScale> temperature_scale;
  std::optional<RawSensorFrames> raw;
  std::uint64_t scenes() const { return scene_names.size(); }
};

// Both check every dataset's size against the grid and the scene count (a RuntimeError naming
// the file and the dataset).
void write_sensor_artifact(const std::string& path, const SensorArtifact& artifact,
                           const io::Provenance& provenance);
SensorArtifact read_sensor_artifact(const io::InputArtifact& input);

}  // namespace lwir::schemas
