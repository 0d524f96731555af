#include "common/schemas/sensor_artifact.h"

#include <fmt/format.h>

#include <array>
#include <nlohmann/json.hpp>

#include "common/core/errors.h"
#include "common/io/attribute_table.h"

namespace lwir::schemas {

namespace {

// sensor.h5's scalar root attributes: one table, written and read alike (the scene names, the
// kelvin scale and a raw stack's layout beside it).
using Row = io::AttributeRow<SensorArtifact>;
const std::array<Row, 4> kAttributes{{
    {"cells_x", &SensorArtifact::cells_x},
    {"cells_y", &SensorArtifact::cells_y},
    {"noise_sigma", &SensorArtifact::noise_sigma},
    {"full_scale", &SensorArtifact::full_scale},
}};

void check_size(const std::string& path, const char* dataset, std::size_t size,
                std::uint64_t expected) {
  if (size != expected)
    throw RuntimeError(
        fmt::format("{}: {} holds {} values, expected {}", path, dataset, size, expected));
}

}  // namespace

void write_sensor_artifact(const std::string& path, const SensorArtifact& artifact,
                           const io::Provenance& provenance) {
  const std::uint64_t count = artifact.scenes(), h = std::uint64_t(artifact.cells_y),
                      w = std::uint64_t(artifact.cells_x);
  check_size(path, sensor_dataset::truth, artifact.truth.size(), count * h * w);
  check_size(path, sensor_dataset::sensor, artifact.sensor.size(), count * h * w);
  io::ArtifactWriter writer(path, provenance);
  writer.write(sensor_dataset::truth, artifact.truth, {count, h, w});
  writer.write(sensor_dataset::sensor, artifact.sensor, {count, h, w});
  auto& file = writer.file();
  file.set_attribute("/", "scenes", nlohmann::json(artifact.scene_names).dump());
  io::write_attributes(file, kAttributes, artifact);
  if (artifact.temperature_scale)
    file.set_attribute("/", "scene_kelvin", artifact.temperature_scale->to_json());
  if (artifact.raw) {
    const auto& frames = *artifact.raw;
    const auto& layout = frames.layout;
    const std::uint64_t rh = std::uint64_t(layout.raw_height), rw = std::uint64_t(layout.raw_width);
    const std::uint64_t flats = frames.flat_frames;
    check_size(path, sensor_dataset::raw, frames.raw.size(), count * rh * rw);
    check_size(path, sensor_dataset::flat_cold, frames.flat_cold.size(), flats * rh * rw);
    check_size(path, sensor_dataset::flat_hot, frames.flat_hot.size(), flats * rh * rw);
    check_size(path, "/raw_gain", frames.gain.size(), rh * rw);
    check_size(path, "/raw_offset", frames.offset.size(), rh * rw);
    writer.write(sensor_dataset::raw, frames.raw, {count, rh, rw});
    writer.write(sensor_dataset::flat_cold, frames.flat_cold, {flats, rh, rw});
    writer.write(sensor_dataset::flat_hot, frames.flat_hot, {flats, rh, rw});
    writer.write("/raw_gain", frames.gain, {rh, rw});
    writer.write("/raw_offset", frames.offset, {rh, rw});
    file.set_attribute("/", "crop_x_px", std::int64_t(layout.crop_x_px));
    file.set_attribute("/", "crop_y_px", std::int64_t(layout.crop_y_px));
    file.set_attribute("/", "binning", std::int64_t(layout.binning));
  }
  writer.commit();
}

SensorArtifact read_sensor_artifact(const io::InputArtifact& input) {
  const auto& file = input.file();
  SensorArtifact artifact;
  io::read_attributes(file, kAttributes, artifact);
  const auto& path = input.record().path;
  if (file.has_attribute("/", "scene_kelvin"))
    artifact.temperature_scale =
        recon::TemperatureScale::from_json(file.string_attribute("/", "scene_kelvin"), path);
  const auto names = io::read_json_value(input, "scenes");
  if (!names.is_array() || names.empty())
    throw RuntimeError(fmt::format("{}: attribute 'scenes' is not a list of scene names", path));
  for (const auto& name : names) {
    if (!name.is_string())
      throw RuntimeError(
          fmt::format("{}: attribute 'scenes' holds a non-name {}", path, name.dump()));
    artifact.scene_names.push_back(name.get<std::string>());
  }
  if (artifact.cells_x <= 0 || artifact.cells_y <= 0)
    throw RuntimeError(
        fmt::format("{}: a grid of {}x{} cells", path, artifact.cells_x, artifact.cells_y));
  const std::uint64_t count = artifact.scenes(), h = std::uint64_t(artifact.cells_y),
                      w = std::uint64_t(artifact.cells_x);
  artifact.truth = input.read<float>(sensor_dataset::truth, {count, h, w}).data;
  artifact.sensor = input.read<float>(sensor_dataset::sensor, {count, h, w}).data;
  if (file.exists(sensor_dataset::raw)) {
    RawSensorFrames frames;
    auto& layout = frames.layout;
    frames.raw = input.read<float>(sensor_dataset::raw, {count, 0, 0}).data;
    const auto shape = file.shape(sensor_dataset::raw);
    layout.raw_height = int(shape[1]);
    layout.raw_width = int(shape[2]);
    layout.binning = int(file.int_attribute("/", "binning"));
    layout.cells_x = artifact.cells_x;
    layout.cells_y = artifact.cells_y;
    layout.crop_x_px = int(file.int_attribute("/", "crop_x_px"));
    layout.crop_y_px = int(file.int_attribute("/", "crop_y_px"));
    const std::uint64_t rh = shape[1], rw = shape[2];
    frames.flat_cold = input.read<float>(sensor_dataset::flat_cold, {0, rh, rw}).data;
    frames.flat_frames = file.shape(sensor_dataset::flat_cold)[0];
    if (frames.flat_frames == 0)
      throw RuntimeError(fmt::format("{}: {} holds no frames", path, sensor_dataset::flat_cold));
    frames.flat_hot =
        input.read<float>(sensor_dataset::flat_hot, {frames.flat_frames, rh, rw}).data;
    frames.gain = input.read<float>("/raw_gain", {rh, rw}).data;
    frames.offset = input.read<float>("/raw_offset", {rh, rw}).data;
    artifact.raw = std::move(frames);
  }
  return artifact;
}

}  // namespace lwir::schemas
