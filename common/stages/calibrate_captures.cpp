#include "common/stages/calibrate_captures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/analysis/calibration_config.h"
#include "common/bolometer/raw_frames.h"
#include "common/bolometer/raw_simulation.h"
#include "common/core/errors.h"
#include "common/io/hdf5_file.h"
#include "common/io/staged_directory.h"
#include "common/logging/log.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/camera_simulation.h"
#include "common/recon/measurement.h"
#include "common/schemas/capture_manifest.h"

namespace lwir::stages {

namespace {

void write_stack(const std::filesystem::path& path, const std::string& dataset,
                 const std::vector<float>& frames, std::size_t count,
                 const bolometer::RawLayout& layout) {
  auto file = io::Hdf5File::create(path.string());
  file.write(dataset, frames,
             {count, std::uint64_t(layout.raw_height), std::uint64_t(layout.raw_width)});
  file.close();
}

}  // namespace

namespace {

// Each source direction inside the camera's grid of directions (the simulator plans for no
// more), refused before any work and naming the key.
void check_directions(cli::StageContext& context, const optics::CameraDescription& camera,
                      const analysis::SyntheticCaptures& synthetic) {
  const optics::CameraGeometry grid(camera.geometry, camera.cells_x, camera.cells_y);
  const double max_x = std::max(std::abs(grid.direction_tangent_x(0)),
                                std::abs(grid.direction_tangent_x(camera.cells_x - 1)));
  const double max_y = std::max(std::abs(grid.direction_tangent_y(0)),
                                std::abs(grid.direction_tangent_y(camera.cells_y - 1)));
  const auto degrees = [](double tangent) { return std::atan(tangent) * 180 / std::numbers::pi; };
  for (const auto& angles : synthetic.directions_deg)
    if (std::abs(std::tan(angles[0] * std::numbers::pi / 180)) > max_x ||
        std::abs(std::tan(angles[1] * std::numbers::pi / 180)) > max_y)
      throw ConfigError(fmt::format(
          "{}: calibrate.synthetic.directions_deg: ({:g}, {:g}) deg lies outside the camera's "
          "grid of directions (within +-{:.1f} deg in x, +-{:.1f} deg in y)",
          context.config().file_path(), angles[0], angles[1], degrees(max_x), degrees(max_y)));
}

// The two flat stacks of the NUC, flats.h5 in the captures' folder.
void write_flats(const std::filesystem::path& folder, const bolometer::RawLayout& layout,
                 const bolometer::RawPattern& pattern, const bolometer::SensorSimConfig& sensor,
                 const bolometer::FlatFieldLevels& levels, double sigma, std::uint64_t seed) {
  auto file = io::Hdf5File::create((folder / "flats.h5").string());
  for (auto [name, level, offset] :
       {std::tuple{"/flat_cold", levels.cold_level, 5000}, {"/flat_hot", levels.hot_level, 7000}})
    file.write(name,
               bolometer::simulate_flat_stack(layout, pattern, sensor, level, sigma,
                                              std::uint64_t(sensor.flat_frames), seed + offset),
               {std::uint64_t(sensor.flat_frames), std::uint64_t(layout.raw_height),
                std::uint64_t(layout.raw_width)});
  file.close();
}

// Direction k's point source as raw frames: the perturbed camera's column scaled to the peak
// level over the background, frames_per_direction noisy frames behind the fixed pattern.
std::vector<float> point_source_frames(const float* column, std::size_t n, std::size_t k,
                                       const analysis::SyntheticCaptures& synthetic,
                                       const bolometer::RawLayout& layout,
                                       const bolometer::RawPattern& pattern,
                                       const bolometer::SensorSimConfig& sensor, double sigma) {
  const double peak = *std::max_element(column, column + n);
  if (!(peak > 0))
    throw RuntimeError(fmt::format(
        "calibrate.synthetic.directions_deg: ({}, {}) deg: the perturbed camera sees nothing "
        "of a source there",
        synthetic.directions_deg[k][0], synthetic.directions_deg[k][1]));
  std::vector<double> cells(n);
  for (std::size_t i = 0; i < n; ++i)
    cells[i] = synthetic.background_level + synthetic.peak_level * column[i] / peak;
  std::vector<float> stack;
  for (int f = 0; f < synthetic.frames_per_direction; ++f) {
    const auto frame =
        bolometer::simulate_raw_frame(layout, pattern, sensor, cells, synthetic.background_level,
                                      sigma, synthetic.seed + 10000 + 1000 * k + std::uint64_t(f));
    stack.insert(stack.end(), frame.begin(), frame.end());
  }
  return stack;
}

}  // namespace

void make_synthetic_captures(cli::StageContext& context, const std::filesystem::path& directory) {
  if (std::filesystem::exists(directory))
    throw ConfigError(fmt::format(
        "--make-captures {}: exists; captures are written into a new folder (remove it or name "
        "another)",
        directory.string()));
  const auto config = context.parse("calibrate", analysis::parse_calibration_config);
  const auto& synthetic = config.synthetic;
  const auto noise = context.parse("noise", recon::parse_noise_config);
  const auto levels = context.parse("flat_field", bolometer::parse_flat_field_config);
  const auto sensor = context.parse("sensor_sim", bolometer::parse_sensor_sim_config);
  const auto mask = context.open_input("fzp-mask");
  auto camera = optics::describe_camera(context.config(), mask, "calibrate");
  // The captures are raw frames in the flat field's units, which have no radiance scale.
  if (noise.model == recon::NoiseModel::netd)
    throw ConfigError(fmt::format(
        "{}: noise.model \"netd\": calibrate's synthetic captures are raw frames in flat-field "
        "units, which have no radiance scale; use \"relative\" or \"absolute\" for them",
        context.config().file_path()));
  check_directions(context, camera, synthetic);
  const auto raster = optics::read_mask_raster(mask);

  // The perturbed camera: the run's own assembly errors plus the truth.
  auto perturbed = camera.simulation.assembly;
  for (int k = 0; k < analysis::Assembly::size; ++k) perturbed[k] += synthetic.truth[k];
  analysis::set_fitted_assembly(camera.simulation, perturbed);
  std::vector<std::array<double, 2>> tangents;
  for (const auto& angles : synthetic.directions_deg)
    tangents.push_back({std::tan(angles[0] * std::numbers::pi / 180),
                        std::tan(angles[1] * std::numbers::pi / 180)});
  // Estimated FFT plans: every evaluation is a new camera, and measuring its plans would
  // cost more than its columns.
  optics::CameraSimulation simulation(camera, raster, context.artifact_dir(),
                                      fft::Planning::estimate);
  logging::log_info(
      "synthetic captures of the camera perturbed by dX {} um, dY {} um, dZ {} um, roll {} deg: "
      "{} direction(s), {} frame(s) each",
      synthetic.truth.offset_x_um, synthetic.truth.offset_y_um, synthetic.truth.gap_change_um,
      synthetic.truth.roll_deg, tangents.size(), synthetic.frames_per_direction);
  const auto columns = simulation.columns_at(tangents);

  const auto layout = bolometer::raw_layout(camera.geometry, camera.cells_x, camera.cells_y);
  const auto pattern = bolometer::make_raw_pattern(layout, sensor, synthetic.seed + 3000);
  const double sigma = synthetic.noise_factor * noise.sigma_for(levels.hot_level);
  const std::size_t n = std::size_t(camera.cells_x) * camera.cells_y;
  io::StagedDirectory staged(directory);
  schemas::CaptureManifest manifest;
  manifest.directory = directory;
  manifest.flat_cold = "flats.h5:/flat_cold";
  manifest.flat_hot = "flats.h5:/flat_hot";
  write_flats(staged.path(), layout, pattern, sensor, levels, sigma, synthetic.seed);
  for (std::size_t k = 0; k < tangents.size(); ++k) {
    const auto stack = point_source_frames(columns.data() + k * n, n, k, synthetic, layout, pattern,
                                           sensor, sigma);
    const std::string name = fmt::format("point_{:02d}.h5", k);
    write_stack(staged.path() / name, "/frames", stack, std::size_t(synthetic.frames_per_direction),
                layout);
    manifest.frames.push_back({name, tangents[k][0], tangents[k][1]});
  }
  manifest.truth = nlohmann::json::object();
  for (int k = 0; k < analysis::Assembly::size; ++k)
    manifest.truth[analysis::assembly_parameter_name(k)] = synthetic.truth[k];
  manifest.truth["noise_sigma_cells"] = sigma;
  manifest.truth["peak_level"] = synthetic.peak_level;
  manifest.truth["background_level"] = synthetic.background_level;
  schemas::write_capture_manifest(staged.path() / schemas::kCaptureManifest, manifest);
  staged.commit();
  logging::log_info("captures in {} (noise sigma {:.4g} per cell per frame)", directory.string(),
                    sigma);
}

}  // namespace lwir::stages
