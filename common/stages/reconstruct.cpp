#include "common/stages/reconstruct.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/bolometer/nuc.h"
#include "common/bolometer/nuc_artifact.h"
#include "common/bolometer/raw_frames.h"
#include "common/bolometer/raw_simulation.h"
#include "common/core/errors.h"
#include "common/core/sha256.h"
#include "common/io/frame_source.h"
#include "common/io/image_io.h"
#include "common/io/input_files.h"
#include "common/io/staged_directory.h"
#include "common/logging/log.h"
#include "common/logging/progress.h"
#include "common/optics/camera_geometry.h"
#include "common/recon/image_quality.h"
#include "common/recon/image_scores_io.h"
#include "common/recon/reconstruct_config.h"
#include "common/recon/reconstructor.h"
#include "common/schemas/reconstruct_artifact.h"
#include "common/schemas/sensor_artifact.h"
#include "common/stages/decoder_factory.h"
#include "common/stages/reconstruct_frames.h"
#include "common/ura/ura_artifact.h"

namespace lwir::stages {
namespace fs = std::filesystem;

namespace {

// Frames given on the command line are not the run's: their outputs go beside the run's own
// reconstruct.h5 (which make keeps up to date from the config), never over it.
fs::path output_folder(cli::StageContext& context, recon::ReconstructConfig& config) {
  if (!context.option("input").empty()) {
    config.input = context.option("input");
    const fs::path out =
        context.option("output").empty()
            ? context.artifact_dir() / "reconstruct-input" / input_output_name(config.input)
            : context.option_output_directory("output");
    logging::log_info("--input: writing into {}", out.string());
    return out;
  }
  if (!context.option("output").empty())
    throw ConfigError("--output is for --input runs; the run's own outputs stay in " +
                      context.artifact_dir().string());
  return context.artifact_dir();
}

// Raw frames: the two-point NUC from the flat fields (the run's own sensor.h5 stacks by default),
// written as nuc.h5.
bolometer::TwoPointNuc raw_frame_nuc(cli::StageContext& context,
                                     const recon::ReconstructConfig& config,
                                     const std::string& spec, bool simulated,
                                     const bolometer::RawLayout& layout,
                                     const bolometer::FlatFieldLevels& levels,
                                     const fs::path& out) {
  std::string cold = config.nuc_cold, hot = config.nuc_hot;
  if (cold.empty() || hot.empty()) {
    if (!simulated)
      throw ConfigError(fmt::format(
          "{}: reconstruct.nuc_cold / nuc_hot: raw input '{}' needs the flat-field frames of "
          "the two-point NUC (a file, directory, glob or file.h5:/dataset each)",
          context.config().file_path(), config.input));
    if (cold.empty()) cold = spec + ":" + schemas::sensor_dataset::flat_cold;
    if (hot.empty()) hot = spec + ":" + schemas::sensor_dataset::flat_hot;
  }
  if (!simulated) {
    note_frame_source(cold, io::resolve_frame_source(cold, schemas::sensor_dataset::flat_cold));
    note_frame_source(hot, io::resolve_frame_source(hot, schemas::sensor_dataset::flat_hot));
  }
  const auto cold_stack = read_flat_stack(cold, schemas::sensor_dataset::flat_cold,
                                          layout.raw_width, layout.raw_height);
  const auto hot_stack =
      read_flat_stack(hot, schemas::sensor_dataset::flat_hot, layout.raw_width, layout.raw_height);
  auto nuc = bolometer::compute_two_point_nuc(cold_stack.values, cold_stack.count, hot_stack.values,
                                              hot_stack.count, layout.raw_width, layout.raw_height,
                                              layout.binning, levels.cold_level, levels.hot_level,
                                              config.nuc_min_response);
  logging::log_info("two-point NUC from {} cold and {} hot frames: {} bad pixel(s) of {}",
                    cold_stack.count, hot_stack.count, nuc.bad_count(), layout.raw_size());
  bolometer::write_nuc_artifact((out / "nuc.h5").string(), {nuc, cold, hot, layout.binning},
                                context.provenance());
  return nuc;
}

// A stack that holds its truth scores the scenes reconstructed from it: PSNR / SSIM and, when it
// records its kelvin scale (sensor.h5's scene_kelvin), as temperature maps.
void score_against_truth(const std::string& stack_path, std::uint64_t frames, int width, int height,
                         const std::vector<float>& stack_scenes,
                         const std::vector<std::size_t>& done_frames,
                         schemas::ReconstructArtifact& manifest) {
  const std::size_t n = std::size_t(width) * std::size_t(height);
  const auto input_file = io::Hdf5File::open_read_only(stack_path);
  if (!input_file.exists(schemas::sensor_dataset::truth) ||
      input_file.shape(schemas::sensor_dataset::truth) !=
          io::Shape{frames, std::uint64_t(height), std::uint64_t(width)})
    return;
  const auto truth = input_file.read_as_float(schemas::sensor_dataset::truth).data;
  std::optional<recon::TemperatureMap> kelvin;
  if (input_file.has_attribute("/", "scene_kelvin"))
    kelvin = recon::TemperatureScale::from_json(input_file.string_attribute("/", "scene_kelvin"),
                                                stack_path)
                 .map();
  for (std::size_t d = 0; d < done_frames.size(); ++d) {
    const std::size_t k = done_frames[d];
    const std::vector<double> expected(truth.begin() + std::ptrdiff_t(k * n),
                                       truth.begin() + std::ptrdiff_t((k + 1) * n));
    const std::vector<double> got(stack_scenes.begin() + std::ptrdiff_t(d * n),
                                  stack_scenes.begin() + std::ptrdiff_t((d + 1) * n));
    manifest.scores.push_back(recon::score_image(expected, got, width, height));
    if (kelvin)
      manifest.temperature_scores.push_back(recon::score_temperature(expected, got, *kelvin));
  }
}

}  // namespace

void run_reconstruct(cli::StageContext& context) {
  auto config = context.parse("reconstruct", recon::parse_reconstruct_config);
  const auto levels = context.parse("flat_field", bolometer::parse_flat_field_config);
  const auto geometry = context.parse("geometry", optics::parse_geometry_config);
  const fs::path out = output_folder(context, config);
  const bool raw = config.input_kind == recon::FrameKind::raw;

  const auto aperture = ura::read_ura_artifact(context.open_input("ura"));
  const int width = aperture.width, height = aperture.height;
  const std::size_t n = std::size_t(width) * height;

  // The method.
  if (config.method == recon::DecoderKind::direct && !aperture.single_aperture())
    throw ConfigError(fmt::format(
        "{}: reconstruct.method: \"direct\" images each direction on its own cell, which only a "
        "camera of one aperture does (ura.family \"single\": a lens or pinhole); this camera's "
        "aperture is \"{}\"",
        context.config().file_path(), name_of(aperture.family, ura::kApertureFamilyNames)));
  const auto method =
      make_reconstructor(config.method,
                         {[&](const std::string& stage) { return context.open_input(stage); },
                          width, height, nullptr, &aperture},
                         config.batch, fft::Planning::measure);

  // The frames: the configured source, or this run's simulated sensor images.
  const bool simulated = config.input.empty();
  std::string spec = config.input;
  if (simulated) spec = context.open_input("sensor-sim").record().path;
  const std::string default_dataset =
      !config.dataset.empty()
          ? config.dataset
          : (raw ? schemas::sensor_dataset::raw : schemas::sensor_dataset::sensor);
  auto source = io::resolve_frame_source(spec, default_dataset);
  if (!simulated) note_frame_source(spec, source);
  FrameReader reader(source);

  const auto layout = bolometer::raw_layout(geometry, width, height);
  const auto nuc =
      raw ? std::optional(raw_frame_nuc(context, config, spec, simulated, layout, levels, out))
          : std::nullopt;

  // Reconstruct in batches.
  const int input_width = raw ? layout.raw_width : width;
  const int input_height = raw ? layout.raw_height : height;
  // A fresh folder swapped in at the end: none of an earlier run's frames stay beside these.
  io::StagedDirectory staged(out / "reconstruct");
  const fs::path output_dir = staged.path();
  std::vector<float> batch_sensor(std::size_t(config.batch) * n), batch_scene(batch_sensor.size());
  std::vector<std::size_t> batch_frames;
  std::vector<float> stack_scenes;  // stack input: all scenes, in order
  std::vector<std::size_t> done_frames;
  schemas::ReconstructArtifact manifest;
  manifest.method = recon::decoder_name(config.method);
  manifest.input = source.label;
  manifest.input_kind = name_of(config.input_kind, recon::kFrameKindNames);
  const std::string stem = source.is_stack ? stack_stem(source) : "";
  const auto flush = [&] {
    const int count = int(batch_frames.size());
    if (count == 0) return;
    const auto start = std::chrono::steady_clock::now();
    method.apply(batch_sensor.data(), batch_scene.data(), count);
    manifest.seconds_reconstructing +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (int b = 0; b < count; ++b) {
      const std::size_t k = batch_frames[std::size_t(b)];
      const std::vector<float> scene(batch_scene.begin() + std::ptrdiff_t(b * n),
                                     batch_scene.begin() + std::ptrdiff_t((b + 1) * n));
      const fs::path relative =
          source.is_stack ? fs::path(stem) / reader.name(k) : fs::path(reader.name(k));
      if (source.is_stack) {
        stack_scenes.insert(stack_scenes.end(), scene.begin(), scene.end());
      } else {
        const fs::path exr = output_dir / (relative.string() + ".exr");
        fs::create_directories(exr.parent_path());
        io::Image image{width, height, 1, scene};
        io::write_image(exr.string(), image, io::SampleFormat::float32);
        manifest.outputs.push_back(relative.string() + ".exr");
      }
      write_preview(output_dir / (relative.string() + ".png"), scene, width, height);
      done_frames.push_back(k);
    }
    batch_frames.clear();
  };

  logging::ProgressReporter progress("reconstruct", reader.count(), "frames");
  std::vector<float> cells(n);
  for (std::size_t k = 0; k < reader.count(); ++k) {
    auto frame = reader.load(k, input_width, input_height, config.saturation_level);
    if (!source.is_stack) manifest.input_sha256[reader.name(k)] = sha256_file_hex(source.files[k]);
    if (!frame.problem.empty()) {
      const std::string message = fmt::format("{}: {}", reader.location(k), frame.problem);
      if (!config.skip_bad)
        throw RuntimeError(message + " (set reconstruct.skip_bad to skip such frames)");
      logging::log_warning("skipped {}", message);
      ++manifest.skipped;
      progress.advance();
      continue;
    }
    float* slot = batch_sensor.data() + batch_frames.size() * n;
    if (raw) {
      bolometer::apply_nuc(*nuc, frame.values.data());
      bolometer::bin_active_area(layout, frame.values.data(), slot);
    } else {
      std::copy(frame.values.begin(), frame.values.end(), slot);
    }
    batch_frames.push_back(k);
    if (int(batch_frames.size()) == config.batch) flush();
    progress.advance();
  }
  flush();
  progress.finish();
  if (done_frames.empty()) throw RuntimeError(fmt::format("{}: no usable frames", source.label));

  if (source.is_stack) {
    const std::string name = stem + ".h5";
    schemas::write_scene_stack(
        (output_dir / name).string(),
        {width, height, stack_scenes, {done_frames.begin(), done_frames.end()}},
        context.provenance());
    manifest.outputs.push_back(name);
    score_against_truth(source.stack_path, reader.count(), width, height, stack_scenes, done_frames,
                        manifest);
    manifest.input_sha256[source.stack_path] = sha256_file_hex(source.stack_path);
  }

  manifest.frames = std::int64_t(done_frames.size());
  manifest.frames_per_second =
      double(done_frames.size()) / std::max(manifest.seconds_reconstructing, 1e-9);
  if (nuc) manifest.nuc_bad_pixels = std::int64_t(nuc->bad_count());
  logging::log_info(
      "{} frame(s) reconstructed with {} ({:.0f} frames/s in the reconstruction), {} "
      "skipped; outputs in {}",
      done_frames.size(), recon::decoder_name(config.method), manifest.frames_per_second,
      manifest.skipped, staged.final_path().string());
  if (!manifest.scores.empty()) {
    const auto mean = recon::mean_scores(manifest.scores);
    logging::log_info(
        "mean against the simulated truth: PSNR {:.2f} dB, SSIM {:.3f} (each frame's range); "
        "{:.2f} dB, {:.3f} (peak 1); CW-SSIM {}",
        mean.psnr_range_db, mean.ssim_range, mean.psnr_peak1_db, mean.ssim_peak1,
        recon::score_text(mean.cw_ssim));
  }
  if (!manifest.temperature_scores.empty()) {
    const auto mean = recon::mean_temperature_score(manifest.temperature_scores);
    logging::log_info(
        "as temperature maps: RMS error {:.3f} K, PSNR {:.2f} dB against each map's range (mean "
        "{:.2f} K)",
        mean.rmse_k, mean.psnr_range_db, mean.range_k);
  }
  staged.commit();
  schemas::write_reconstruct_artifact((out / context.stage().artifact).string(), manifest,
                                      context.provenance());
}

}  // namespace lwir::stages
