// Long on purpose (about 560 lines): the calibration's steps in the order run_calibrate lists
// them (inputs, flats, captures, the capture model, the fit, its record, the frames' figure).
#include "common/stages/calibrate.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>

#include "common/analysis/as_built_config.h"
#include "common/analysis/assembly_fit.h"
#include "common/analysis/calibration_config.h"
#include "common/bolometer/nuc.h"
#include "common/bolometer/raw_frames.h"
#include "common/bolometer/raw_simulation.h"
#include "common/core/errors.h"
#include "common/core/sha256.h"
#include "common/io/atomic_file.h"
#include "common/io/curve_plot.h"
#include "common/io/frame_source.h"
#include "common/io/input_files.h"
#include "common/logging/log.h"
#include "common/logging/progress.h"
#include "common/optics/camera_simulation.h"
#include "common/optics/radiometry.h"
#include "common/recon/reconstruct_config.h"
#include "common/schemas/calibration_artifact.h"
#include "common/schemas/capture_manifest.h"
#include "common/stages/calibrate_captures.h"
#include "common/stages/reconstruct_frames.h"

namespace lwir::stages {

namespace fs = std::filesystem;

namespace {

double degrees(double tangent) {
  return std::atan(tangent) * 180 / std::numbers::pi;
}

// A point-source capture after the NUC and binning: the mean of its frames.
struct Capture {
  analysis::PointSourceFrame frame;
  std::size_t frames_averaged = 0;
  double noise_sigma = 0;  // per cell of the mean
};

double median(std::vector<double> values) {
  const auto middle = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The cells' temporal noise of one frame: the hot flats' spread per cell after NUC and binning.
double flat_noise_per_cell(const io::FrameStack& hot, const bolometer::TwoPointNuc& nuc,
                           const bolometer::RawLayout& layout) {
  const std::size_t n = layout.cell_count(), raw = layout.raw_size();
  std::vector<double> sum(n, 0.0), sum2(n, 0.0);
  std::vector<float> frame(raw), cells(n);
  for (std::size_t k = 0; k < hot.count; ++k) {
    std::copy(hot.values.begin() + std::ptrdiff_t(k * raw),
              hot.values.begin() + std::ptrdiff_t((k + 1) * raw), frame.begin());
    bolometer::apply_nuc(nuc, frame.data());
    bolometer::bin_active_area(layout, frame.data(), cells.data());
    for (std::size_t i = 0; i < n; ++i) {
      sum[i] += cells[i];
      sum2[i] += double(cells[i]) * cells[i];
    }
  }
  double variance = 0;
  const double count = double(hot.count);
  for (std::size_t i = 0; i < n; ++i)
    variance += std::max(0.0, (sum2[i] - sum[i] * sum[i] / count) / (count - 1));
  return std::sqrt(variance / double(n));
}

// The images of the figure, 0..1 over the captured frame's range.
std::vector<float> normalised(const std::vector<double>& image, double low, double high) {
  std::vector<float> out(image.size());
  for (std::size_t i = 0; i < image.size(); ++i)
    out[i] = float(std::clamp((image[i] - low) / std::max(high - low, 1e-30), 0.0, 1.0));
  return out;
}

}  // namespace

namespace {

// What the run's camera and the captures are, before any fitting.
struct CalibrationInputs {
  analysis::CalibrationConfig config;
  std::string captures;  // the captures' folder
  schemas::CaptureManifest manifest;
  bolometer::FlatFieldLevels levels;
  optics::CameraDescription nominal_camera;
  optics::MaskRaster raster;
  bolometer::RawLayout layout;
  int width = 0, height = 0;
  std::size_t cells() const { return std::size_t(width) * std::size_t(height); }
  std::string in_folder(const std::string& spec) const {
    return (manifest.directory / spec).string();
  }
};

// Every captured direction lies in the camera's field: the direction grid's extent, half a cell
// beyond its outer directions.
void check_directions_in_field(const CalibrationInputs& in,
                               const optics::CameraGeometry& geometry) {
  const double tx_low = geometry.direction_tangent_x(-0.5),
               tx_high = geometry.direction_tangent_x(in.width - 0.5);
  const double ty_low = geometry.direction_tangent_y(-0.5),
               ty_high = geometry.direction_tangent_y(in.height - 0.5);
  for (std::size_t k = 0; k < in.manifest.frames.size(); ++k) {
    const auto& frame = in.manifest.frames[k];
    if (frame.tangent_x < std::min(tx_low, tx_high) ||
        frame.tangent_x > std::max(tx_low, tx_high) ||
        frame.tangent_y < std::min(ty_low, ty_high) || frame.tangent_y > std::max(ty_low, ty_high))
      throw ConfigError(fmt::format(
          "{}: frames[{}] ({}): the direction ({:.2f}, {:.2f}) deg is outside the camera's field "
          "({:.2f} to {:.2f} deg by {:.2f} to {:.2f} deg)",
          (in.manifest.directory / schemas::kCaptureManifest).string(), k, frame.file,
          degrees(frame.tangent_x), degrees(frame.tangent_y), degrees(std::min(tx_low, tx_high)),
          degrees(std::max(tx_low, tx_high)), degrees(std::min(ty_low, ty_high)),
          degrees(std::max(ty_low, ty_high))));
  }
}

// The two-point NUC from the flats, the noise of one frame's cells and, with the flats'
// temperatures, kelvin per unit.
struct FlatCalibration {
  bolometer::TwoPointNuc nuc;
  double frame_noise = 0;
  double kelvin_per_unit = 0;  // 0 without the flats' temperatures
};

FlatCalibration calibrate_flats(const CalibrationInputs& in) {
  const auto note = [](const std::string& spec, const std::string& dataset) {
    note_frame_source(spec, io::resolve_frame_source(spec, dataset));
  };
  const auto& layout = in.layout;
  const std::string cold = in.in_folder(in.manifest.flat_cold),
                    hot = in.in_folder(in.manifest.flat_hot);
  note(cold, "/flat_cold");
  note(hot, "/flat_hot");
  const auto cold_stack = read_flat_stack(cold, "/flat_cold", layout.raw_width, layout.raw_height);
  const auto hot_stack = read_flat_stack(hot, "/flat_hot", layout.raw_width, layout.raw_height);
  if (cold_stack.count < 1)
    throw RuntimeError(fmt::format("{}: holds no cold flat frame; at least 1 is needed", cold));
  if (hot_stack.count < 2)
    throw RuntimeError(
        fmt::format("{}: {} hot flat frame(s); at least 2 are needed to measure the frames' noise",
                    hot, hot_stack.count));
  FlatCalibration flats{
      bolometer::compute_two_point_nuc(cold_stack.values, cold_stack.count, hot_stack.values,
                                       hot_stack.count, layout.raw_width, layout.raw_height,
                                       layout.binning, in.levels.cold_level, in.levels.hot_level),
      0, 0};
  flats.frame_noise = flat_noise_per_cell(hot_stack, flats.nuc, layout);
  logging::log_info(
      "two-point NUC from {} cold and {} hot frames ({} bad pixels); noise {:.4g} per cell per "
      "frame",
      cold_stack.count, hot_stack.count, flats.nuc.bad_count(), flats.frame_noise);
  // With the flats' temperatures, the corrected cells are linear in band radiance between them
  // (cold_level at the cold flat, hot_level at the hot): kelvin per unit at the cold flat's
  // temperature by the exact band integral over the camera's spectrum.
  if (in.manifest.flat_hot_k > 0) {
    const optics::SceneKelvin temperatures{in.manifest.flat_cold_k, in.manifest.flat_hot_k};
    flats.kelvin_per_unit = temperatures.kelvin_per_unit(in.nominal_camera.spectrum, 0.0) /
                            (in.levels.hot_level - in.levels.cold_level);
    logging::log_info(
        "flats at {:g} K and {:g} K: {:.4g} K per unit; the unit's raw NETD (one frame, one "
        "cell) {:.1f} mK",
        in.manifest.flat_cold_k, in.manifest.flat_hot_k, flats.kelvin_per_unit,
        1e3 * flats.frame_noise * flats.kelvin_per_unit);
  }
  return flats;
}

// Each capture: its frames checked, corrected, binned and averaged; a dark one refused.
std::vector<Capture> read_captures(const CalibrationInputs& in, const FlatCalibration& flats) {
  const std::size_t n = in.cells();
  std::vector<Capture> capture_list;
  for (const auto& entry : in.manifest.frames) {
    const std::string spec = in.in_folder(entry.file);
    auto source = io::resolve_frame_source(spec, "/frames");
    note_frame_source(spec, source);
    FrameReader reader(source);
    if (reader.count() == 0)
      throw RuntimeError(fmt::format("{}: holds no frame; a capture needs at least one", spec));
    Capture capture;
    capture.frame.name = entry.file;
    capture.frame.tangent_x = entry.tangent_x;
    capture.frame.tangent_y = entry.tangent_y;
    capture.frame.cells.assign(n, 0.0);
    std::vector<float> cells(n);
    for (std::size_t f = 0; f < reader.count(); ++f) {
      auto loaded =
          reader.load(f, in.layout.raw_width, in.layout.raw_height, in.config.saturation_level);
      if (!loaded.problem.empty())
        throw RuntimeError(fmt::format("{}: {}", reader.location(f), loaded.problem));
      bolometer::apply_nuc(flats.nuc, loaded.values.data());
      bolometer::bin_active_area(in.layout, loaded.values.data(), cells.data());
      for (std::size_t i = 0; i < n; ++i) capture.frame.cells[i] += cells[i];
    }
    capture.frames_averaged = reader.count();
    for (auto& value : capture.frame.cells) value /= double(capture.frames_averaged);
    capture.noise_sigma = flats.frame_noise / std::sqrt(double(capture.frames_averaged));
    const auto& values = capture.frame.cells;
    const double peak = *std::max_element(values.begin(), values.end()) - median(values);
    if (!(peak >= in.config.min_signal_to_noise * capture.noise_sigma))
      throw RuntimeError(
          fmt::format("{}: dark: its brightest cell is {:.3g} noise sigma above the median, below "
                      "calibrate.min_signal_to_noise {} (is the source on, and in the field?)",
                      spec, peak / capture.noise_sigma, in.config.min_signal_to_noise));
    capture_list.push_back(std::move(capture));
  }
  return capture_list;
}

// A point source must be recognisable: its frame correlates with the start geometry's column at
// some shift within the search.
void check_point_sources(const CalibrationInputs& in, const std::vector<Capture>& capture_list,
                         const std::vector<std::vector<double>>& start_columns) {
  for (std::size_t k = 0; k < capture_list.size(); ++k) {
    const double best =
        analysis::peak_correlation(capture_list[k].frame.cells, start_columns[k], in.width,
                                   in.height, in.config.fit.max_shift_cells);
    if (best < in.config.min_correlation)
      throw RuntimeError(fmt::format(
          "{}: no point source found: the frame correlates at most {:.3f} with the camera's "
          "response to a source at ({:.2f}, {:.2f}) deg (calibrate.min_correlation {}); is it a "
          "point source at that direction?",
          in.in_folder(capture_list[k].frame.name), best, degrees(capture_list[k].frame.tangent_x),
          degrees(capture_list[k].frame.tangent_y), in.config.min_correlation));
  }
}

std::string describe_assembly(const analysis::Assembly& a) {
  return fmt::format("dX {:.2f} um, dY {:.2f} um, dZ {:.2f} um, roll {:.3f} deg", a.offset_x_um,
                     a.offset_y_um, a.gap_change_um, a.roll_deg);
}

// The fit of the assembly to the captures (analysis/assembly_fit.h), refused when it did not
// converge or leaves a residual far above the frames' noise.
analysis::AssemblyFit fit_captures(const CalibrationInputs& in,
                                   const std::vector<Capture>& capture_list,
                                   const analysis::AssemblyModel& model,
                                   const analysis::Assembly& start, double cell_pitch_um,
                                   double noise) {
  auto fit_config = in.config.fit;
  fit_config.width = in.width;
  fit_config.height = in.height;
  fit_config.cell_pitch_um = cell_pitch_um;
  std::vector<analysis::PointSourceFrame> frames;
  for (const auto& capture : capture_list) frames.push_back(capture.frame);
  logging::log_info("fitting {} of dX, dY, dZ, roll to {} capture(s), {} cells each",
                    fit_config.parameters.size(), frames.size(), in.cells());
  logging::ProgressReporter progress(
      "calibrate",
      std::uint64_t(fit_config.max_iterations) * 2 * (fit_config.parameters.size() + 2),
      "evaluations (at most)");
  const auto fit = analysis::fit_assembly(
      frames, model, start, fit_config,
      [&](int evaluations, const analysis::Assembly& a, double rms) {
        progress.advance();
        logging::log_info(
            "evaluation {}: dX {:.3f} um, dY {:.3f} um, dZ {:.3f} um, roll {:.4f} "
            "deg: rms {:.4g}",
            evaluations, a.offset_x_um, a.offset_y_um, a.gap_change_um, a.roll_deg, rms);
      });
  progress.finish();
  if (!fit.converged || fit.rms > in.config.max_residual_over_noise * noise)
    throw RuntimeError(fmt::format(
        "calibrate: the fit did not converge ({}; rms residual {:.4g}, {:.2f}x the frames' noise "
        "{:.4g}, limit calibrate.max_residual_over_noise {}); best parameters: {}; nothing "
        "written",
        fit.stop_reason, fit.rms, fit.rms / noise, noise, in.config.max_residual_over_noise,
        describe_assembly(fit.fitted)));
  return fit;
}
// The record: as_built.json, and calibrate.h5's `calibration`.
nlohmann::json calibration_record(const CalibrationInputs& in, const analysis::AssemblyFit& fit,
                                  const analysis::Assembly& nominal, const FlatCalibration& flats,
                                  double noise, const optics::ColumnCounts& counts, double seconds,
                                  const analysis::AsBuiltSource& as_built,
                                  const fs::path& as_built_config) {
  const auto& captures = in.captures;
  const auto& manifest = in.manifest;
  const auto& fit_config = in.config.fit;
  const double kelvin_per_unit = flats.kelvin_per_unit, frame_noise = flats.frame_noise;
  const auto& simulation = as_built.fitted_simulation;
  nlohmann::json calibration;
  calibration["captures"] = captures;
  calibration["unit"] = as_built.unit;
  calibration["captures_sha256"] = as_built.captures_sha256;
  calibration["fitted_parameters"] = nlohmann::json::array();
  for (int p : fit_config.parameters)
    calibration["fitted_parameters"].push_back(analysis::assembly_parameter_name(p));
  calibration["parameters"] = nlohmann::json::object();
  for (int k = 0; k < analysis::Assembly::size; ++k) {
    nlohmann::json entry = {{"nominal", nominal[k]},
                            {"start", fit.start[k]},
                            {"fitted", fit.fitted[k]},
                            {"sigma", fit.sigma[k]},
                            {"change", fit.fitted[k] - nominal[k]}};
    const std::string name = analysis::assembly_parameter_name(k);
    if (manifest.truth.is_object() && manifest.truth.contains(name)) {
      const double truth = nominal[k] + manifest.truth.at(name).get<double>();
      entry["truth"] = truth;
      entry["error"] = fit.fitted[k] - truth;
      if (fit.sigma[k] > 0) entry["error_over_sigma"] = (fit.fitted[k] - truth) / fit.sigma[k];
    }
    calibration["parameters"][name] = entry;
  }
  calibration["correlation_matrix"] = fit.correlation_matrix;
  calibration["correlation_shift_cells"] = fit.correlation_shift_cells;
  calibration["rms_residual"] = fit.rms;
  calibration["noise_sigma"] = noise;
  calibration["residual_over_noise"] = fit.rms / noise;
  if (kelvin_per_unit > 0) {
    calibration["kelvin_per_unit"] = kelvin_per_unit;
    calibration["raw_netd_mk"] = 1e3 * frame_noise * kelvin_per_unit;
    calibration["noise_mk"] = 1e3 * noise * kelvin_per_unit;
    calibration["rms_residual_mk"] = 1e3 * fit.rms * kelvin_per_unit;
  }
  calibration["evaluations"] = fit.evaluations;
  calibration["iterations"] = fit.iterations;
  calibration["converged"] = fit.converged;
  calibration["stop_reason"] = fit.stop_reason;
  calibration["columns_simulated"] = counts.simulated;
  calibration["columns_from_cache"] = counts.reused;
  calibration["seconds"] = seconds;
  calibration["as_built_config"] = as_built_config.string();
  calibration["as_built_simulation"] = simulation;

  return calibration;
}

// The frames at the fit and at the nominal geometry, each with its own a and b: calibrate.h5's
// images, the figure, and each frame's entry in the record.
struct FrameComparison {
  schemas::CalibrationArtifact artifact;
  io::ImageGrid grid;
  nlohmann::json frames;
};

FrameComparison compare_frames(const CalibrationInputs& in,
                               const std::vector<Capture>& capture_list,
                               const std::vector<std::vector<double>>& fitted_columns,
                               const std::vector<std::vector<double>>& nominal_columns) {
  const int width = in.width, height = in.height;
  const std::size_t n = in.cells();
  FrameComparison out;
  auto& artifact = out.artifact;
  artifact.width = width;
  artifact.height = height;
  auto& grid = out.grid;
  grid.title =
      "calibrate: captured point sources against the simulated camera (each row: "
      "one direction; shown over the captured frame's range)";
  grid.column_labels = {"captured (NUC, binned)", "simulated, fitted geometry",
                        "simulated, nominal geometry", "captured - fitted (x10, mid-grey 0)"};
  grid.image_width = width;
  grid.image_height = height;
  out.frames = nlohmann::json::array();
  for (std::size_t k = 0; k < capture_list.size(); ++k) {
    const auto& y = capture_list[k].frame.cells;
    const auto at_fit = analysis::project_frame(y, fitted_columns[k]);
    const auto at_nominal = analysis::project_frame(y, nominal_columns[k]);
    std::vector<double> fitted_image(n), nominal_image(n), residual(n);
    for (std::size_t i = 0; i < n; ++i) {
      fitted_image[i] = at_fit.gain * fitted_columns[k][i] + at_fit.background;
      nominal_image[i] = at_nominal.gain * nominal_columns[k][i] + at_nominal.background;
      residual[i] = y[i] - fitted_image[i];
      artifact.captured.push_back(float(y[i]));
      artifact.fitted.push_back(float(fitted_image[i]));
      artifact.nominal.push_back(float(nominal_image[i]));
    }
    out.frames.push_back(
        {{"file", capture_list[k].frame.name},
         {"tangent", {capture_list[k].frame.tangent_x, capture_list[k].frame.tangent_y}},
         {"direction_deg",
          {degrees(capture_list[k].frame.tangent_x), degrees(capture_list[k].frame.tangent_y)}},
         {"frames_averaged", capture_list[k].frames_averaged},
         {"noise_sigma", capture_list[k].noise_sigma},
         {"gain", at_fit.gain},
         {"background", at_fit.background},
         {"rms_residual", at_fit.rms},
         {"correlation", at_fit.correlation},
         {"rms_residual_nominal", at_nominal.rms},
         {"correlation_nominal", at_nominal.correlation}});
    const double low = *std::min_element(y.begin(), y.end()),
                 high = *std::max_element(y.begin(), y.end());
    grid.row_labels.push_back(fmt::format("{:.1f}, {:.1f} deg",
                                          degrees(capture_list[k].frame.tangent_x),
                                          degrees(capture_list[k].frame.tangent_y)));
    grid.images.push_back(normalised(y, low, high));
    grid.images.push_back(normalised(fitted_image, low, high));
    grid.images.push_back(normalised(nominal_image, low, high));
    std::vector<double> shown(n);
    for (std::size_t i = 0; i < n; ++i)
      shown[i] = 0.5 + 10 * residual[i] / std::max(high - low, 1e-30);
    grid.images.push_back(normalised(shown, 0, 1));
  }
  return out;
}
// The as-built config's source: the run's config with the fitted assembly, named after the unit
// (one run directory per calibrated unit) and recording what it was fitted for.
analysis::AsBuiltSource as_built_source(cli::StageContext& context, const CalibrationInputs& in,
                                        const analysis::AssemblyFit& fit) {
  analysis::AsBuiltSource as_built;
  as_built.base_config = context.config().file_path();
  as_built.captures_dir = in.captures;
  as_built.captures_sha256 =
      sha256_file_hex((fs::path(in.captures) / schemas::kCaptureManifest).string());
  as_built.unit = analysis::as_built_unit(in.captures, as_built.captures_sha256, in.config.unit);
  as_built.calibration_artifact = context.output_path(context.stage().artifact);
  for (int k = 0; k < analysis::Assembly::size; ++k)
    as_built.fitted_simulation[analysis::assembly_simulation_key(k)] = fit.fitted[k];
  as_built.fitted_simulation["mask_roll_resampling"] = "bilinear";
  return as_built;
}

// The run's camera and the captures: the config, the captures' manifest, the flat levels, the
// nominal camera and its mask, before any fitting.
CalibrationInputs read_inputs(cli::StageContext& context) {
  CalibrationInputs in;
  in.config = context.parse("calibrate", analysis::parse_calibration_config);
  const std::string captures_option = context.option("captures");
  in.captures = !captures_option.empty() ? captures_option : in.config.captures;
  if (in.captures.empty())
    throw ConfigError(fmt::format(
        "{}: calibrate needs the captured frames: --captures DIR (make CAPTURES=DIR) or "
        "calibrate.captures",
        context.config().file_path()));
  in.manifest = schemas::read_capture_manifest(in.captures);
  in.levels = context.parse("flat_field", bolometer::parse_flat_field_config);
  const auto mask = context.open_input("fzp-mask");
  in.nominal_camera = optics::describe_camera(context.config(), mask, "calibrate");
  in.raster = optics::read_mask_raster(mask);
  in.width = in.nominal_camera.cells_x;
  in.height = in.nominal_camera.cells_y;
  in.layout = bolometer::raw_layout(in.nominal_camera.geometry, in.width, in.height);
  return in;
}

// The model the fit compares the captures with: the columns of the captured directions for the
// camera assembled with a given assembly (its simulated columns counted).
class CaptureModel {
 public:
  CaptureModel(const CalibrationInputs& in, const std::vector<Capture>& captures,
               std::filesystem::path run_dir)
      : in_(in), run_dir_(std::move(run_dir)) {
    for (const auto& capture : captures)
      tangents_.push_back({capture.frame.tangent_x, capture.frame.tangent_y});
  }
  std::vector<std::vector<double>> operator()(const analysis::Assembly& assembly) {
    auto camera = in_.nominal_camera;
    analysis::set_fitted_assembly(camera.simulation, assembly);
    // Estimated FFT plans: every evaluation is a new camera, and measuring its plans would
    // cost more than its columns.
    optics::CameraSimulation simulation(camera, in_.raster, run_dir_, fft::Planning::estimate);
    const auto columns = simulation.columns_at(tangents_, &counts_);
    const std::size_t n = in_.cells();
    std::vector<std::vector<double>> out(tangents_.size());
    for (std::size_t k = 0; k < tangents_.size(); ++k)
      out[k].assign(columns.begin() + std::ptrdiff_t(k * n),
                    columns.begin() + std::ptrdiff_t((k + 1) * n));
    return out;
  }
  const optics::ColumnCounts& counts() const { return counts_; }

 private:
  const CalibrationInputs& in_;
  const std::filesystem::path run_dir_;
  std::vector<std::array<double, 2>> tangents_;
  optics::ColumnCounts counts_;
};

// The frames' noise per cell, the RMS over the captures.
double captures_noise(const std::vector<Capture>& captures) {
  double noise = 0;
  for (const auto& capture : captures) noise += capture.noise_sigma * capture.noise_sigma;
  return std::sqrt(noise / double(captures.size()));
}

void log_fit(const analysis::AssemblyFit& fit, double noise, double kelvin_per_unit,
             std::size_t simulated, double seconds) {
  logging::log_info("as built: {} (1 sigma: {:.2f} um, {:.2f} um, {:.2f} um, {:.3f} deg)",
                    describe_assembly(fit.fitted), fit.sigma[0], fit.sigma[1], fit.sigma[2],
                    fit.sigma[3]);
  logging::log_info(
      "rms residual {:.4g} = {:.2f}x the frames' noise{}; {} evaluations, {} columns "
      "simulated, {:.1f} s",
      fit.rms, fit.rms / noise,
      kelvin_per_unit > 0
          ? fmt::format(" ({:.1f} mK against {:.1f} mK)", 1e3 * fit.rms * kelvin_per_unit,
                        1e3 * noise * kelvin_per_unit)
          : std::string(),
      fit.evaluations, simulated, seconds);
}

// calibrate.h5, as_built.json, the as-built config (after calibrate.h5, whose hash it records)
// and the figure of the frames.
void write_outputs(cli::StageContext& context, const FrameComparison& comparison,
                   const nlohmann::json& calibration, const analysis::AsBuiltSource& as_built,
                   const fs::path& as_built_config) {
  schemas::write_calibration_artifact(context.output_path(context.stage().artifact).string(),
                                      comparison.artifact, context.provenance());
  io::write_text_atomically(context.side_output("as_built.json"), calibration.dump(2) + "\n");
  auto record = as_built;
  record.calibration_sha256 = sha256_file_hex(as_built.calibration_artifact.string());
  io::write_text_atomically(context.side_output(as_built_config.filename().string()),
                            analysis::as_built_document(record, as_built_config).dump(2) + "\n");
  io::write_image_grid(context.side_output("calibrate_frames.png").string(), comparison.grid, 200);
  logging::log_info("the as-built camera: make -f Makefile.pipeline CONFIG={} bfgs-fit",
                    as_built_config.string());
}

}  // namespace

void run_calibrate(cli::StageContext& context) {
  if (const std::string make = context.option("make-captures"); !make.empty())
    return make_synthetic_captures(context, make);
  const auto started = std::chrono::steady_clock::now();
  const auto in = read_inputs(context);
  const optics::CameraGeometry geometry(in.nominal_camera.geometry, in.width, in.height);
  check_directions_in_field(in, geometry);
  const auto flats = calibrate_flats(in);
  const auto capture_list = read_captures(in, flats);

  CaptureModel columns(in, capture_list, context.artifact_dir());
  const analysis::AssemblyModel model = [&](const analysis::Assembly& assembly) {
    return columns(assembly);
  };
  const analysis::Assembly nominal = in.nominal_camera.simulation.assembly;
  analysis::Assembly start = nominal;
  for (int k = 0; k < analysis::Assembly::size; ++k) start[k] += in.config.start[k];
  check_point_sources(in, capture_list, model(start));
  const double noise = captures_noise(capture_list);
  const auto fit = fit_captures(in, capture_list, model, start, geometry.cell_pitch_um(), noise);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  const auto as_built = as_built_source(context, in, fit);
  const fs::path as_built_config = analysis::as_built_config_path(
      context.artifact_dir(), fs::path(context.config().file_path()).stem().string(),
      as_built.unit);
  auto calibration = calibration_record(in, fit, nominal, flats, noise, columns.counts(), seconds,
                                        as_built, as_built_config);
  auto comparison = compare_frames(in, capture_list, model(fit.fitted), model(nominal));
  calibration["frames"] = comparison.frames;
  comparison.artifact.calibration = calibration;
  log_fit(fit, noise, flats.kelvin_per_unit, columns.counts().simulated, seconds);
  write_outputs(context, comparison, calibration, as_built, as_built_config);
}

}  // namespace lwir::stages
