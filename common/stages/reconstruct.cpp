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

// The decoder of reconstruct.method (`direct` only for a camera of one aperture).
recon::Reconstructor make_method(cli::StageContext& context, const recon::ReconstructConfig& config,
                                 const ura::CodedAperture& aperture) {
  if (config.method == recon::DecoderKind::direct && !aperture.single_aperture())
    throw ConfigError(fmt::format(
        "{}: reconstruct.method: \"direct\" images each direction on its own cell, which only a "
        "camera of one aperture does (ura.family \"single\": a lens or pinhole); this camera's "
        "aperture is \"{}\"",
        context.config().file_path(), name_of(aperture.family, ura::kApertureFamilyNames)));
  return make_reconstructor(config.method,
                            {[&](const std::string& stage) { return context.open_input(stage); },
                             aperture.width, aperture.height, nullptr, &aperture},
                            config.batch, fft::Planning::measure);
}

// The frames: the configured source, or this run's simulated sensor images.
struct FrameInput {
  bool simulated = false;
  std::string spec;
  io::FrameSource source;
};

FrameInput open_frames(cli::StageContext& context, const recon::ReconstructConfig& config,
                       bool raw) {
  FrameInput input;
  input.simulated = config.input.empty();
  input.spec = input.simulated ? context.open_input("sensor-sim").record().path : config.input;
  const std::string default_dataset =
      !config.dataset.empty()
          ? config.dataset
          : (raw ? schemas::sensor_dataset::raw : schemas::sensor_dataset::sensor);
  input.source = io::resolve_frame_source(input.spec, default_dataset);
  if (!input.simulated) note_frame_source(input.spec, input.source);
  return input;
}

// Sensor images decoded in batches of reconstruct.batch: each scene an EXR (a stack input's kept
// for its HDF5 stack) and a PNG preview in the staged folder.
class BatchDecoder {
 public:
  BatchDecoder(const recon::Reconstructor& method, const FrameReader& reader,
               const io::FrameSource& source, int width, int height, int batch, fs::path output_dir,
               schemas::ReconstructArtifact& manifest)
      : method_(method),
        reader_(reader),
        source_(source),
        width_(width),
        height_(height),
        batch_(batch),
        n_(std::size_t(width) * std::size_t(height)),
        output_dir_(std::move(output_dir)),
        manifest_(manifest),
        stem_(source.is_stack ? stack_stem(source) : ""),
        sensor_(std::size_t(batch) * n_),
        scene_(sensor_.size()) {}
  // Where frame k's r x s cells go, then add(k) once they are there.
  float* next_slot() { return sensor_.data() + frames_.size() * n_; }
  void add(std::size_t k) {
    frames_.push_back(k);
    if (int(frames_.size()) == batch_) flush();
  }
  void flush();
  const std::string& stem() const { return stem_; }
  const std::vector<float>& stack_scenes() const { return stack_scenes_; }
  const std::vector<std::size_t>& done_frames() const { return done_frames_; }

 private:
  const recon::Reconstructor& method_;
  const FrameReader& reader_;
  const io::FrameSource& source_;
  const int width_, height_, batch_;
  const std::size_t n_;
  const fs::path output_dir_;
  schemas::ReconstructArtifact& manifest_;
  const std::string stem_;
  std::vector<float> sensor_, scene_;
  std::vector<std::size_t> frames_;
  std::vector<float> stack_scenes_;  // stack input: all scenes, in order
  std::vector<std::size_t> done_frames_;
};

void BatchDecoder::flush() {
  const int count = int(frames_.size());
  if (count == 0) return;
  const auto start = std::chrono::steady_clock::now();
  method_.apply(sensor_.data(), scene_.data(), count);
  manifest_.seconds_reconstructing +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (int b = 0; b < count; ++b) {
    const std::size_t k = frames_[std::size_t(b)];
    const std::vector<float> scene(scene_.begin() + std::ptrdiff_t(b * n_),
                                   scene_.begin() + std::ptrdiff_t((b + 1) * n_));
    const fs::path relative =
        source_.is_stack ? fs::path(stem_) / reader_.name(k) : fs::path(reader_.name(k));
    if (source_.is_stack) {
      stack_scenes_.insert(stack_scenes_.end(), scene.begin(), scene.end());
    } else {
      const fs::path exr = output_dir_ / (relative.string() + ".exr");
      fs::create_directories(exr.parent_path());
      io::Image image{width_, height_, 1, scene};
      io::write_image(exr.string(), image, io::SampleFormat::float32);
      manifest_.outputs.push_back(relative.string() + ".exr");
    }
    write_preview(output_dir_ / (relative.string() + ".png"), scene, width_, height_);
    done_frames_.push_back(k);
  }
  frames_.clear();
}

// Every frame of the source into the decoder: checked (a bad one skipped with skip_bad, else
// refused naming it), a raw one NUC-corrected and binned.
void decode_frames(const FrameReader& reader, const FrameInput& input,
                   const recon::ReconstructConfig& config, const bolometer::RawLayout& layout,
                   const std::optional<bolometer::TwoPointNuc>& nuc, int width, int height,
                   BatchDecoder& decoder, schemas::ReconstructArtifact& manifest) {
  const bool raw = nuc.has_value();
  const int input_width = raw ? layout.raw_width : width;
  const int input_height = raw ? layout.raw_height : height;
  logging::ProgressReporter progress("reconstruct", reader.count(), "frames");
  for (std::size_t k = 0; k < reader.count(); ++k) {
    auto frame = reader.load(k, input_width, input_height, config.saturation_level);
    if (!input.source.is_stack)
      manifest.input_sha256[reader.name(k)] = sha256_file_hex(input.source.files[k]);
    if (!frame.problem.empty()) {
      const std::string message = fmt::format("{}: {}", reader.location(k), frame.problem);
      if (!config.skip_bad)
        throw RuntimeError(message + " (set reconstruct.skip_bad to skip such frames)");
      logging::log_warning("skipped {}", message);
      ++manifest.skipped;
      progress.advance();
      continue;
    }
    float* slot = decoder.next_slot();
    if (raw) {
      bolometer::apply_nuc(*nuc, frame.values.data());
      bolometer::bin_active_area(layout, frame.values.data(), slot);
    } else {
      std::copy(frame.values.begin(), frame.values.end(), slot);
    }
    decoder.add(k);
    progress.advance();
  }
  decoder.flush();
  progress.finish();
  if (decoder.done_frames().empty())
    throw RuntimeError(fmt::format("{}: no usable frames", input.source.label));
}

void log_summary(const schemas::ReconstructArtifact& manifest, const std::string& method,
                 const fs::path& final_path) {
  logging::log_info(
      "{} frame(s) reconstructed with {} ({:.0f} frames/s in the reconstruction), {} "
      "skipped; outputs in {}",
      manifest.frames, method, manifest.frames_per_second, manifest.skipped, final_path.string());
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
  const auto method = make_method(context, config, aperture);
  auto input = open_frames(context, config, raw);
  FrameReader reader(input.source);
  const auto layout = bolometer::raw_layout(geometry, width, height);
  const auto nuc = raw ? std::optional(raw_frame_nuc(context, config, input.spec, input.simulated,
                                                     layout, levels, out))
                       : std::nullopt;

  // A fresh folder swapped in at the end: none of an earlier run's frames stay beside these.
  io::StagedDirectory staged(out / "reconstruct");
  schemas::ReconstructArtifact manifest;
  manifest.method = recon::decoder_name(config.method);
  manifest.input = input.source.label;
  manifest.input_kind = name_of(config.input_kind, recon::kFrameKindNames);
  BatchDecoder decoder(method, reader, input.source, width, height, config.batch, staged.path(),
                       manifest);
  decode_frames(reader, input, config, layout, nuc, width, height, decoder, manifest);
  const auto& done_frames = decoder.done_frames();
  if (input.source.is_stack) {
    const std::string name = decoder.stem() + ".h5";
    schemas::write_scene_stack(
        (staged.path() / name).string(),
        {width, height, decoder.stack_scenes(), {done_frames.begin(), done_frames.end()}},
        context.provenance());
    manifest.outputs.push_back(name);
    score_against_truth(input.source.stack_path, reader.count(), width, height,
                        decoder.stack_scenes(), done_frames, manifest);
    manifest.input_sha256[input.source.stack_path] = sha256_file_hex(input.source.stack_path);
  }
  manifest.frames = std::int64_t(done_frames.size());
  manifest.frames_per_second =
      double(done_frames.size()) / std::max(manifest.seconds_reconstructing, 1e-9);
  if (nuc) manifest.nuc_bad_pixels = std::int64_t(nuc->bad_count());
  log_summary(manifest, recon::decoder_name(config.method), staged.final_path());
  staged.commit();
  schemas::write_reconstruct_artifact((out / context.stage().artifact).string(), manifest,
                                      context.provenance());
}

}  // namespace lwir::stages
