#include "common/stages/reconstruct.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/bolometer/nuc.h"
#include "common/bolometer/raw_frames.h"
#include "common/bolometer/raw_simulation.h"
#include "common/core/errors.h"
#include "common/core/sha256.h"
#include "common/io/frame_source.h"
#include "common/io/image_io.h"
#include "common/logging/log.h"
#include "common/logging/progress.h"
#include "common/optics/camera_geometry.h"
#include "common/recon/image_quality.h"
#include "common/recon/reconstruct_config.h"
#include "common/recon/reconstructor.h"
#include "common/stages/bfgs_fit.h"
#include "common/stages/tikhonov.h"
#include "common/ura/ura_artifact.h"

namespace lwir::stages {
namespace {

namespace fs = std::filesystem;

// One input frame as floats [height][width], or why it cannot be used.
struct LoadedFrame {
  std::vector<float> values;
  std::string problem;
};

// Frames of a source, one at a time: stack entries from memory, images from disk.
class FrameReader {
 public:
  explicit FrameReader(io::FrameSource& source) : source_(source) {
    if (source.is_stack) stack_ = io::read_stack(source);
  }
  std::size_t count() const { return source_.names.size(); }
  const std::string& name(std::size_t k) const { return source_.names[k]; }
  std::string location(std::size_t k) const {
    return source_.is_stack ? fmt::format("{}:{}[{}]", source_.stack_path, source_.dataset, k)
                            : source_.files[k];
  }
  LoadedFrame load(std::size_t k, int width, int height, double saturation_level) const {
    LoadedFrame frame;
    if (source_.is_stack) {
      if (stack_.width != width || stack_.height != height) {
        frame.problem = fmt::format("frames are {}x{}, expected {}x{}", stack_.width, stack_.height,
                                    width, height);
        return frame;
      }
      const std::size_t size = std::size_t(width) * height;
      frame.values.assign(stack_.values.begin() + std::ptrdiff_t(k * size),
                          stack_.values.begin() + std::ptrdiff_t((k + 1) * size));
    } else {
      io::Image image;
      try {
        image = io::read_image(source_.files[k]);
      } catch (const std::exception& error) {
        frame.problem = fmt::format("unreadable ({})", error.what());
        return frame;
      }
      if (image.channels != 1) {
        frame.problem = fmt::format("has {} channels, expected 1", image.channels);
        return frame;
      }
      if (image.width != width || image.height != height) {
        frame.problem =
            fmt::format("is {}x{}, expected {}x{}", image.width, image.height, width, height);
        return frame;
      }
      frame.values = std::move(image.pixels);
    }
    frame.problem = recon::frame_problem(frame.values.data(), width, height, saturation_level);
    return frame;
  }

 private:
  io::FrameSource& source_;
  io::FrameStack stack_;
};

// All frames of a flat-field source as one stack (images or an HDF5 stack).
io::FrameStack read_flat_stack(const std::string& spec, const std::string& default_dataset,
                               int width, int height) {
  auto source = io::resolve_frame_source(spec, default_dataset);
  FrameReader reader(source);
  io::FrameStack stack;
  stack.width = width;
  stack.height = height;
  for (std::size_t k = 0; k < reader.count(); ++k) {
    auto frame = reader.load(k, width, height, 0);
    if (!frame.problem.empty())
      throw RuntimeError(fmt::format("{}: flat-field frame {}", reader.location(k), frame.problem));
    stack.values.insert(stack.values.end(), frame.values.begin(), frame.values.end());
    ++stack.count;
  }
  return stack;
}

// The documented 8-bit preview: the 0.5th..99.5th percentile of the frame mapped to 0..255.
void write_preview(const fs::path& path, const std::vector<float>& scene, int width, int height) {
  std::vector<float> sorted(scene);
  std::sort(sorted.begin(), sorted.end());
  const float low = sorted[std::size_t(0.005 * double(sorted.size() - 1))];
  const float high = sorted[std::size_t(0.995 * double(sorted.size() - 1))];
  fs::create_directories(path.parent_path());
  io::write_image(path.string(),
                  io::grey_image(scene, width, height, low, high > low ? high : low + 1e-6f),
                  io::SampleFormat::uint8);
}

std::string stack_stem(const io::FrameSource& source) {
  std::string dataset = source.dataset;
  std::replace(dataset.begin(), dataset.end(), '/', '_');
  return fs::path(source.stack_path).stem().string() + dataset;
}

// A directory name for the outputs of `--input SPEC`: its last path component without extension
// or dataset ("frames/*.exr" -> "frames", "stack.h5:/sensor" -> "stack").
std::string input_output_name(std::string spec) {
  if (const auto colon = spec.find(".h5:"); colon != std::string::npos) spec.resize(colon + 3);
  fs::path path(spec);
  while (!path.empty() && (path.filename().empty() ||
                           path.filename().string().find_first_of("*?[") != std::string::npos))
    path = path.parent_path();
  std::string name = path.stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return name.empty() ? "input" : name;
}

}  // namespace

void run_reconstruct(cli::StageContext& context) {
  auto config = context.parse("reconstruct", recon::parse_reconstruct_config);
  const auto levels = context.parse("flat_field", bolometer::parse_flat_field_config);
  const auto geometry = context.parse("geometry", optics::parse_geometry_config);
  // Frames given on the command line are not the run's: their outputs go beside the run's own
  // reconstruct.h5 (which make keeps up to date from the config), never over it.
  fs::path out = context.artifact_dir();
  if (!context.option("input").empty()) {
    config.input = context.option("input");
    out = context.option("output").empty()
              ? context.artifact_dir() / "reconstruct-input" / input_output_name(config.input)
              : fs::path(context.option("output"));
    logging::log_info("--input: writing into {}", out.string());
  } else if (!context.option("output").empty()) {
    throw ConfigError("--output is for --input runs; the run's own outputs stay in " +
                      context.artifact_dir().string());
  }
  const bool raw = config.input_kind == "raw";

  const auto aperture = ura::read_ura_artifact(context.open_input("ura"));
  const int width = aperture.width, height = aperture.height;
  const std::size_t n = std::size_t(width) * height;

  // The method.
  std::optional<recon::Reconstructor> method;
  if (config.method == "fstar") {
    const auto fstar = stages::read_fstar_artifact(context.open_input("tikhonov"), width, height);
    method = recon::Reconstructor::dense(fstar.fstar, n, config.batch);
  } else {
    const auto ustar = context.open_input("bfgs-fit");
    if (config.method == "ustar")
      method = recon::Reconstructor::ustar(stages::read_ustar_model(ustar), config.batch);
    else
      method = recon::Reconstructor::decoder(
          aperture, ustar.file().double_attribute("/", "decoder_flat_gain"), config.batch);
  }

  // The frames: the configured source, or this run's simulated sensor images.
  const bool simulated = config.input.empty();
  std::string spec = config.input;
  if (simulated) spec = context.open_input("sensor-sim").record().path;
  const std::string default_dataset =
      !config.dataset.empty() ? config.dataset : (raw ? "/raw" : "/sensor");
  auto source = io::resolve_frame_source(spec, default_dataset);
  FrameReader reader(source);

  // Raw frames: the two-point NUC from the flat fields, written as nuc.h5.
  const auto layout = bolometer::raw_layout(geometry, width, height);
  std::optional<bolometer::TwoPointNuc> nuc;
  if (raw) {
    std::string cold = config.nuc_cold, hot = config.nuc_hot;
    if (cold.empty() || hot.empty()) {
      if (!simulated)
        throw ConfigError(fmt::format(
            "{}: reconstruct.nuc_cold / nuc_hot: raw input '{}' needs the flat-field frames of "
            "the two-point NUC (a file, directory, glob or file.h5:/dataset each)",
            context.config().file_path(), config.input));
      if (cold.empty()) cold = spec + ":/flat_cold";
      if (hot.empty()) hot = spec + ":/flat_hot";
    }
    const auto cold_stack =
        read_flat_stack(cold, "/flat_cold", layout.raw_width, layout.raw_height);
    const auto hot_stack = read_flat_stack(hot, "/flat_hot", layout.raw_width, layout.raw_height);
    nuc = bolometer::compute_two_point_nuc(cold_stack.values, cold_stack.count, hot_stack.values,
                                           hot_stack.count, layout.raw_width, layout.raw_height,
                                           layout.binning, levels.cold_level, levels.hot_level,
                                           config.nuc_min_response);
    logging::log_info("two-point NUC from {} cold and {} hot frames: {} bad pixel(s) of {}",
                      cold_stack.count, hot_stack.count, nuc->bad_count(), layout.raw_size());
    io::ArtifactWriter writer((out / "nuc.h5").string(), context.provenance());
    const std::uint64_t rh = std::uint64_t(layout.raw_height), rw = std::uint64_t(layout.raw_width);
    writer.write("/gain", nuc->gain, {rh, rw});
    writer.write("/offset", nuc->offset, {rh, rw});
    writer.write("/bad", nuc->bad, {rh, rw});
    writer.file().set_attribute("/", "cold_level", levels.cold_level);
    writer.file().set_attribute("/", "hot_level", levels.hot_level);
    writer.file().set_attribute("/", "cold_frames", cold);
    writer.file().set_attribute("/", "hot_frames", hot);
    writer.file().set_attribute("/", "binning", std::int64_t(layout.binning));
    writer.commit();
  }

  // Reconstruct in batches.
  const int input_width = raw ? layout.raw_width : width;
  const int input_height = raw ? layout.raw_height : height;
  const fs::path output_dir = out / "reconstruct";
  fs::create_directories(output_dir);
  std::vector<float> batch_sensor(std::size_t(config.batch) * n), batch_scene(batch_sensor.size());
  std::vector<std::size_t> batch_frames;
  std::vector<float> stack_scenes;  // stack input: all scenes, in order
  std::vector<std::size_t> done_frames;
  std::size_t skipped = 0;
  double reconstruct_seconds = 0;
  nlohmann::json outputs = nlohmann::json::array();
  const std::string stem = source.is_stack ? stack_stem(source) : "";
  const auto flush = [&] {
    const int count = int(batch_frames.size());
    if (count == 0) return;
    const auto start = std::chrono::steady_clock::now();
    method->apply(batch_sensor.data(), batch_scene.data(), count);
    reconstruct_seconds +=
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
        outputs.push_back(relative.string() + ".exr");
      }
      write_preview(output_dir / (relative.string() + ".png"), scene, width, height);
      done_frames.push_back(k);
    }
    batch_frames.clear();
  };

  logging::ProgressReporter progress("reconstruct", reader.count(), "frames");
  std::vector<float> cells(n);
  nlohmann::json input_hashes = nlohmann::json::object();
  for (std::size_t k = 0; k < reader.count(); ++k) {
    auto frame = reader.load(k, input_width, input_height, config.saturation_level);
    if (!source.is_stack) input_hashes[reader.name(k)] = sha256_file_hex(source.files[k]);
    if (!frame.problem.empty()) {
      const std::string message = fmt::format("{}: {}", reader.location(k), frame.problem);
      if (!config.skip_bad)
        throw RuntimeError(message + " (set reconstruct.skip_bad to skip such frames)");
      logging::log_warning("skipped {}", message);
      ++skipped;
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

  // A stack input: the scenes as one HDF5 stack, with PSNR when the stack has the truth.
  std::vector<double> psnr;
  if (source.is_stack) {
    const std::string name = stem + ".h5";
    io::ArtifactWriter stack_writer((output_dir / name).string(), context.provenance());
    const std::uint64_t count = done_frames.size();
    stack_writer.write("/scene", stack_scenes,
                       {count, std::uint64_t(height), std::uint64_t(width)});
    std::vector<std::int64_t> indices(done_frames.begin(), done_frames.end());
    stack_writer.write("/frame_index", indices, {count});
    stack_writer.commit();
    outputs.push_back(name);
    const auto input_file = io::Hdf5File::open_read_only(source.stack_path);
    if (input_file.exists("/truth") &&
        input_file.shape("/truth") ==
            io::Shape{reader.count(), std::uint64_t(height), std::uint64_t(width)}) {
      const auto truth = input_file.read_as_float("/truth").data;
      for (std::size_t d = 0; d < done_frames.size(); ++d) {
        const std::size_t k = done_frames[d];
        const std::vector<double> expected(truth.begin() + std::ptrdiff_t(k * n),
                                           truth.begin() + std::ptrdiff_t((k + 1) * n));
        const std::vector<double> got(stack_scenes.begin() + std::ptrdiff_t(d * n),
                                      stack_scenes.begin() + std::ptrdiff_t((d + 1) * n));
        psnr.push_back(recon::psnr_db(expected, got));
      }
    }
    input_hashes[source.stack_path] = sha256_file_hex(source.stack_path);
  }

  const double frames_per_second = double(done_frames.size()) / std::max(reconstruct_seconds, 1e-9);
  logging::log_info(
      "{} frame(s) reconstructed with {} ({:.0f} frames/s in the reconstruction), {} "
      "skipped; outputs in {}",
      done_frames.size(), config.method, frames_per_second, skipped, output_dir.string());
  if (!psnr.empty()) {
    double mean = 0;
    for (double value : psnr) mean += value;
    logging::log_info("mean PSNR against the simulated truth: {:.2f} dB",
                      mean / double(psnr.size()));
  }

  io::ArtifactWriter writer((out / context.stage().artifact).string(), context.provenance());
  if (!psnr.empty()) writer.write("/psnr_db", psnr, {psnr.size()});
  auto& file = writer.file();
  file.set_attribute("/", "method", config.method);
  file.set_attribute("/", "input", source.label);
  file.set_attribute("/", "input_kind", config.input_kind);
  file.set_attribute("/", "input_sha256", input_hashes.dump());
  file.set_attribute("/", "outputs", outputs.dump());
  file.set_attribute("/", "frames", std::int64_t(done_frames.size()));
  file.set_attribute("/", "skipped", std::int64_t(skipped));
  file.set_attribute("/", "seconds_reconstructing", reconstruct_seconds);
  file.set_attribute("/", "frames_per_second", frames_per_second);
  if (nuc) file.set_attribute("/", "nuc_bad_pixels", std::int64_t(nuc->bad_count()));
  writer.commit();
}

ReconstructSummary read_reconstruct_summary(const io::InputArtifact& input) {
  const auto& file = input.file();
  return {int(file.int_attribute("/", "frames")), file.string_attribute("/", "input_kind"),
          file.string_attribute("/", "method"), file.double_attribute("/", "frames_per_second")};
}

}  // namespace lwir::stages
