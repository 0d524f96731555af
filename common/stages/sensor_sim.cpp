#include "common/stages/sensor_sim.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <tuple>

#include "common/bolometer/raw_simulation.h"
#include "common/core/errors.h"
#include "common/logging/log.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/imaging_matrix.h"
#include "common/recon/quality_report.h"
#include "common/recon/scenes.h"
#include "common/recon/tikhonov.h"
#include "common/schemas/sensor_artifact.h"

namespace lwir::stages {

void run_sensor_sim(cli::StageContext& context) {
  const auto config = context.parse("sensor_sim", bolometer::parse_sensor_sim_config);
  const auto levels = context.parse("flat_field", bolometer::parse_flat_field_config);
  auto noise = context.parse("noise", recon::parse_noise_config);
  const auto geometry = context.parse("geometry", optics::parse_geometry_config);

  const auto f_input = context.open_input("kirchhoff-sim");
  const auto imaging = optics::read_imaging_matrix(f_input);
  noise = recon::noise_for_imaging_matrix(noise, f_input);
  const int width = imaging.width, height = imaging.height;
  const std::uint64_t n = imaging.size();
  const auto& f = imaging.f;
  const double full_scale = recon::full_scale_signal(f, n);
  const double sigma = noise.sigma_for(full_scale);

  const recon::SimulatedCamera camera(f, width, height, sigma, noise.seed);
  auto scenes =
      recon::quality_scenes(width, height, config.kaist_root, noise.seed + 101, config.test_scenes);
  if (config.lace_target) scenes.push_back({"lace", recon::lace_target(width, height)});
  if (scenes.empty()) throw RuntimeError("sensor_sim: no scenes (test_scenes is 0 and no KAIST)");
  schemas::SensorArtifact artifact;
  artifact.cells_x = width;
  artifact.cells_y = height;
  artifact.noise_sigma = sigma;
  artifact.full_scale = full_scale;
  artifact.temperature_scale = recon::TemperatureScale{
      noise.scene,
      optics::read_imaging_matrix_spectrum_slice(f_input, "for the truth's kelvin scale")};
  std::vector<std::vector<double>> noiseless;
  for (std::size_t t = 0; t < scenes.size(); ++t) {
    auto y = camera.noiseless(scenes[t].truth);
    noiseless.push_back(y);
    camera.add_noise(y.data(), noise.seed + 2000 + t);
    artifact.scene_names.push_back(scenes[t].name);
    artifact.truth.insert(artifact.truth.end(), scenes[t].truth.begin(), scenes[t].truth.end());
    artifact.sensor.insert(artifact.sensor.end(), y.begin(), y.end());
  }
  logging::log_info(
      "{} scenes imaged through the {}x{}-cell F, noise sigma {:.4g} ({}; full scale {:.4g})",
      scenes.size(), width, height, sigma, noise.describe(), full_scale);

  if (config.raw) {
    schemas::RawSensorFrames frames;
    frames.layout = bolometer::raw_layout(geometry, width, height);
    const auto& layout = frames.layout;
    const auto pattern = bolometer::make_raw_pattern(layout, config, noise.seed + 3000);
    for (std::size_t t = 0; t < scenes.size(); ++t) {
      const auto frame = bolometer::simulate_raw_frame(
          layout, pattern, config, noiseless[t], levels.cold_level, sigma, noise.seed + 4000 + t);
      frames.raw.insert(frames.raw.end(), frame.begin(), frame.end());
    }
    frames.flat_frames = std::uint64_t(config.flat_frames);
    for (auto [stack, level, seed] : {std::tuple{&frames.flat_cold, levels.cold_level, 5000},
                                      {&frames.flat_hot, levels.hot_level, 7000}})
      *stack = bolometer::simulate_flat_stack(layout, pattern, config, level, sigma,
                                              frames.flat_frames, noise.seed + std::uint64_t(seed));
    frames.gain = pattern.gain;
    frames.offset = pattern.offset;
    logging::log_info("raw frames {}x{} px (active area at x={}, y={}), {} flat frames per level",
                      layout.raw_width, layout.raw_height, layout.crop_x_px, layout.crop_y_px,
                      frames.flat_frames);
    artifact.raw = std::move(frames);
  }
  schemas::write_sensor_artifact(context.output_path(context.stage().artifact).string(), artifact,
                                 context.provenance());
}

}  // namespace lwir::stages
