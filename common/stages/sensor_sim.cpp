#include "common/stages/sensor_sim.h"

#include <nlohmann/json.hpp>

#include "common/bolometer/raw_simulation.h"
#include "common/core/errors.h"
#include "common/logging/log.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/imaging_matrix.h"
#include "common/recon/quality_report.h"
#include "common/recon/scenes.h"
#include "common/recon/tikhonov.h"

namespace lwir::stages {

void run_sensor_sim(cli::StageContext& context) {
  const auto config = context.parse("sensor_sim", bolometer::parse_sensor_sim_config);
  const auto levels = context.parse("flat_field", bolometer::parse_flat_field_config);
  const auto noise = context.parse("noise", recon::parse_noise_config);
  const auto geometry = context.parse("geometry", optics::parse_geometry_config);

  const auto f_input = context.open_input("kirchhoff-sim");
  const auto imaging = optics::read_imaging_matrix(f_input);
  const int width = imaging.width, height = imaging.height;
  const std::uint64_t n = imaging.size();
  const auto& f = imaging.f;
  const double full_scale = recon::full_scale_signal(f, n);
  const double sigma = noise.relative_sigma * full_scale;

  const recon::SimulatedCamera camera(f, width, height, sigma, noise.seed);
  const auto scenes =
      recon::quality_scenes(width, height, config.kaist_root, noise.seed + 101, config.test_scenes);
  if (scenes.empty()) throw RuntimeError("sensor_sim: no scenes (test_scenes is 0 and no KAIST)");
  const std::uint64_t count = scenes.size();
  std::vector<float> truth, sensor;
  std::vector<std::vector<double>> noiseless;
  for (std::size_t t = 0; t < scenes.size(); ++t) {
    auto y = camera.noiseless(scenes[t].truth);
    noiseless.push_back(y);
    camera.add_noise(y.data(), noise.seed + 2000 + t);
    truth.insert(truth.end(), scenes[t].truth.begin(), scenes[t].truth.end());
    sensor.insert(sensor.end(), y.begin(), y.end());
  }
  logging::log_info(
      "{} scenes imaged through the {}x{}-cell F, noise sigma {:.4g} ({} of full scale {:.4g})",
      count, width, height, sigma, noise.relative_sigma, full_scale);

  io::ArtifactWriter writer(context.output_path(context.stage().artifact).string(),
                            context.provenance());
  const std::uint64_t h = std::uint64_t(height), w = std::uint64_t(width);
  writer.write("/truth", truth, {count, h, w});
  writer.write("/sensor", sensor, {count, h, w});
  auto& file = writer.file();
  nlohmann::json names = nlohmann::json::array();
  for (const auto& scene : scenes) names.push_back(scene.name);
  file.set_attribute("/", "scenes", names.dump());
  file.set_attribute("/", "cells_x", std::int64_t(width));
  file.set_attribute("/", "cells_y", std::int64_t(height));
  file.set_attribute("/", "noise_sigma", sigma);
  file.set_attribute("/", "full_scale", full_scale);

  if (config.raw) {
    const auto layout = bolometer::raw_layout(geometry, width, height);
    const auto pattern = bolometer::make_raw_pattern(layout, config, noise.seed + 3000);
    const std::uint64_t rh = std::uint64_t(layout.raw_height), rw = std::uint64_t(layout.raw_width);
    std::vector<float> raw;
    for (std::size_t t = 0; t < scenes.size(); ++t) {
      const auto frame = bolometer::simulate_raw_frame(
          layout, pattern, config, noiseless[t], levels.cold_level, sigma, noise.seed + 4000 + t);
      raw.insert(raw.end(), frame.begin(), frame.end());
    }
    writer.write("/raw", raw, {count, rh, rw});
    const std::uint64_t flats = std::uint64_t(config.flat_frames);
    for (const auto& [name, level, seed] : {std::tuple{"/flat_cold", levels.cold_level, 5000},
                                            {"/flat_hot", levels.hot_level, 7000}}) {
      std::vector<float> stack;
      const std::vector<double> uniform(n, level);
      for (std::uint64_t k = 0; k < flats; ++k) {
        const auto frame = bolometer::simulate_raw_frame(
            layout, pattern, config, uniform, level, sigma, noise.seed + std::uint64_t(seed) + k);
        stack.insert(stack.end(), frame.begin(), frame.end());
      }
      writer.write(name, stack, {flats, rh, rw});
    }
    writer.write("/raw_gain", pattern.gain, {rh, rw});
    writer.write("/raw_offset", pattern.offset, {rh, rw});
    file.set_attribute("/", "crop_x_px", std::int64_t(layout.crop_x_px));
    file.set_attribute("/", "crop_y_px", std::int64_t(layout.crop_y_px));
    file.set_attribute("/", "binning", std::int64_t(layout.binning));
    logging::log_info("raw frames {}x{} px (active area at x={}, y={}), {} flat frames per level",
                      layout.raw_width, layout.raw_height, layout.crop_x_px, layout.crop_y_px,
                      flats);
  }
  writer.commit();
}

}  // namespace lwir::stages
