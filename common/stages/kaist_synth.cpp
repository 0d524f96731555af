// Long on purpose (about 500 lines): the dataset's steps in the order run_kaist_synth lists them
// (inputs, frame selection, inputs by content, reset, batches, index and COCO, packs, manifest).
#include "common/stages/kaist_synth.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/core/errors.h"
#include "common/core/sha256.h"
#include "common/io/atomic_file.h"
#include "common/io/image_io.h"
#include "common/io/input_files.h"
#include "common/kaist/bbgt.h"
#include "common/kaist/coco.h"
#include "common/kaist/kaist_layout.h"
#include "common/kaist/synth_config.h"
#include "common/kaist/synth_crops.h"
#include "common/logging/log.h"
#include "common/logging/progress.h"
#include "common/optics/imaging_matrix.h"
#include "common/recon/fstar_artifact.h"
#include "common/recon/reconstructor.h"
#include "common/recon/tikhonov.h"
#include "common/recon/ustar_artifact.h"
#include "common/schemas/kaist_artifacts.h"

namespace lwir::stages {
namespace {

namespace fs = std::filesystem;

// Paths of one output crop, relative to the dataset root.
struct CropPaths {
  std::string visible, lwir, lensless_png, lensless_exr, fstar_exr, annotation;
};
CropPaths crop_paths(const kaist::FrameId& id, int crop) {
  const std::string video = fmt::format("set{:02d}/V{:03d}", id.set, id.video);
  const std::string stem = fmt::format("I{:05d}_c{}", id.frame, crop);
  return {video + "/visible/" + stem + ".png",
          "images/" + video + "/lwir/" + stem + ".png",
          video + "/lwir_lensless/" + stem + ".png",
          video + "/lwir_lensless/" + stem + ".exr",
          video + "/lwir_lensless_fstar/" + stem + ".exr",
          "annotations/" + video + "/" + stem + ".txt"};
}
std::string images(const std::string& relative) {
  return "images/" + relative;
}

struct LoadedFrame {
  kaist::FrameFiles files;
  io::Image visible, lwir;
  std::vector<kaist::BbgtObject> objects;
  std::string problem;
};

LoadedFrame load_frame(const kaist::FrameFiles& files) {
  LoadedFrame frame;
  frame.files = files;
  try {
    if (files.visible.empty()) throw RuntimeError(files.lwir + ": no visible counterpart");
    if (files.lwir.empty()) throw RuntimeError(files.visible + ": no LWIR counterpart");
    if (files.annotation.empty())
      throw RuntimeError(files.lwir + ": no annotation file annotations/" + files.id.key() +
                         ".txt");
    frame.visible = io::read_image(files.visible, 3);
    frame.lwir = io::read_image(files.lwir, 1);  // grey, often stored as RGB
    if (frame.visible.width != frame.lwir.width || frame.visible.height != frame.lwir.height)
      throw RuntimeError(fmt::format("{}: {}x{}, but the visible frame is {}x{}", files.lwir,
                                     frame.lwir.width, frame.lwir.height, frame.visible.width,
                                     frame.visible.height));
    if (frame.visible.channels < 3)
      throw RuntimeError(files.visible + ": a visible frame needs 3 channels");
    frame.objects = kaist::read_bbgt(files.annotation);
  } catch (const std::exception& error) {
    frame.problem = error.what();
  }
  return frame;
}

void write_png(const fs::path& path, const std::vector<float>& values, int width, int height,
               int channels) {
  io::Image image{width, height, channels, values};
  for (auto& value : image.pixels) value = std::clamp(value, 0.0f, 1.0f);
  io::write_image(path.string(), image, io::SampleFormat::uint8, io::Durability::rename_only);
}

// What the final pass needs about every finished crop: read back from the annotation files.
struct CropRecord {
  kaist::FrameId id;
  int crop = 0;
};

// The sensor's noise for the manifest and the COCO info (netd only: the paper's relative recipe
// writes the files it always wrote), with the raw frame's NETD at the centre cell: sigma over
// F 1 there, in mK.
nlohmann::json sensor_noise_record(const recon::NoiseConfig& resolved_noise,
                                   const std::vector<float>& f, int width, int height) {
  if (resolved_noise.model != recon::NoiseModel::netd) return nlohmann::json();
  const std::size_t n = std::size_t(width) * std::size_t(height);
  auto record = resolved_noise.to_json();
  const std::size_t centre = std::size_t(height / 2) * std::size_t(width) + std::size_t(width / 2);
  double uniform = 0;
  for (std::size_t j = 0; j < n; ++j) uniform += f[centre * n + j];
  record["raw_netd_mk_centre"] = 1e3 * recon::raw_netd_k(resolved_noise.sensor_noise, uniform);
  return record;
}

// The frames of kaist_synth.frame_list (a missing one kept, reported as a missing pair), or every
// frame the strides keep.
std::vector<kaist::FrameFiles> select_frames(const kaist::SynthConfig& config,
                                             const std::string& root) {
  auto all_frames = kaist::find_frames(root);
  std::vector<kaist::FrameFiles> frames;
  if (!config.frame_list.empty()) {
    std::map<kaist::FrameId, kaist::FrameFiles> by_id;
    for (auto& files : all_frames) by_id[files.id] = files;
    for (const auto& id : kaist::read_frame_list(config.frame_list)) {
      auto found = by_id.find(id);
      if (found == by_id.end()) {
        kaist::FrameFiles missing;
        missing.id = id;
        frames.push_back(missing);
      } else {
        frames.push_back(found->second);
      }
    }
  } else {
    for (auto& files : all_frames)
      if (kaist::keep_by_stride(files.id, config.train_stride, config.test_stride))
        frames.push_back(files);
  }
  if (frames.empty()) throw RuntimeError(fmt::format("{}: no KAIST frames selected", root));
  return frames;
}

// The KAIST files are inputs by content (common/io/input_files.h): the listing of the root and
// every selected frame's image and annotation, also of the frames a resumed run skips. Returns
// the digest of their sizes and times: a changed frame rebuilds the dataset.
std::string note_kaist_inputs(const std::string& root,
                              const std::vector<kaist::FrameFiles>& frames) {
  io::note_input_tree(root);
  Sha256 frame_files;
  for (const auto& files : frames)
    for (const auto* path : {&files.lwir, &files.annotation}) {
      if (path->empty() || !fs::exists(*path)) continue;
      io::note_input_file(*path);
      frame_files.update(fmt::format("{} {} {}\n", *path, fs::file_size(*path),
                                     fs::last_write_time(*path).time_since_epoch().count()));
    }
  return frame_files.hex_digest();
}

// A changed config or input (new F, new U*, a changed KAIST file) rebuilds the dataset;
// otherwise the run resumes.
void reset_if_changed(const fs::path& out, const nlohmann::json& state) {
  const fs::path state_path = out / ".state.json";
  std::string previous;
  if (fs::exists(state_path)) {
    std::ifstream in(state_path);
    previous.assign(std::istreambuf_iterator<char>(in), {});
  }
  if (previous == state.dump()) return;
  if (!previous.empty()) logging::log_info("config or inputs changed: rebuilding {}", out.string());
  for (const char* sub : {"images", "annotations", "coco", "pack", "manifest.json"})
    fs::remove_all(out / sub);
  io::write_text_atomically(state_path, state.dump());
}

// What the batches make: the dataset's frames, crops and their files.
struct SynthJob {
  const kaist::SynthConfig* config = nullptr;
  fs::path out;
  int width = 0, height = 0;  // a crop's cells
  int crop_total = 0;
  const kaist::SynthOptics* optics = nullptr;
  const kaist::GreyKelvin* grey_kelvin = nullptr;  // kaist_synth.lwir_kelvin, if given
  bool fstar = false;
};

struct BatchesDone {
  std::size_t skipped = 0;
  std::vector<std::string> skipped_frames;
};

// One batch of frames: decoded in parallel, imaged and reconstructed crop by crop
// (kaist::synthesize_crops: F x as one GEMM, U* by batched FFTs), written in parallel; each
// crop's annotation last, in crop order (the frame's completion marker).
void make_batch(const SynthJob& job, const std::vector<kaist::FrameFiles>& batch,
                BatchesDone& done) {
  const auto& config = *job.config;
  const int width = job.width, height = job.height;
  std::vector<LoadedFrame> loaded(batch.size());
#pragma omp parallel for schedule(dynamic)
  for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(batch.size()); ++k)
    loaded[std::size_t(k)] = load_frame(batch[std::size_t(k)]);
  struct Crop {
    std::size_t frame;
    int index;
    kaist::CropRegion region;
  };
  std::vector<Crop> crops;
  for (std::size_t k = 0; k < loaded.size(); ++k) {
    auto& frame = loaded[k];
    if (!frame.problem.empty()) {
      if (!config.skip_bad)
        throw RuntimeError(frame.problem + " (set kaist_synth.skip_bad to skip such frames)");
      logging::log_warning("skipped {}", frame.problem);
      ++done.skipped;
      done.skipped_frames.push_back(frame.files.id.key());
      continue;
    }
    const auto regions =
        kaist::frame_crops(config, frame.lwir.width, frame.lwir.height, width, height);
    for (int c = 0; c < int(regions.size()); ++c) crops.push_back({k, c, regions[std::size_t(c)]});
  }
  std::vector<kaist::CropJob> jobs;
  for (const auto& crop : crops) {
    const auto& frame = loaded[crop.frame];
    jobs.push_back({&frame.visible, &frame.lwir, crop.region, frame.files.id, crop.index});
  }
  const auto results = kaist::synthesize_crops(jobs, *job.optics);
  const auto& out = job.out;
#pragma omp parallel for schedule(dynamic)
  for (std::ptrdiff_t c = 0; c < std::ptrdiff_t(crops.size()); ++c) {
    const auto& crop = crops[std::size_t(c)];
    const auto& result = results[std::size_t(c)];
    const auto paths = crop_paths(loaded[crop.frame].files.id, crop.index);
    write_png(out / images(paths.visible), result.visible_rgb, width, height, 3);
    write_png(out / paths.lwir, result.lwir, width, height, 1);
    if (job.grey_kelvin) {  // the preview on the lwir crop's grey scale: back through kelvin
      std::vector<float> grey(result.lensless.size());
      for (std::size_t p = 0; p < grey.size(); ++p)
        grey[p] = float(job.grey_kelvin->grey_of_scene(result.lensless[p]));
      write_png(out / images(paths.lensless_png), grey, width, height, 1);
    } else {
      write_png(out / images(paths.lensless_png), result.lensless, width, height, 1);
    }
    io::write_image((out / images(paths.lensless_exr)).string(),
                    io::Image{width, height, 1, result.lensless}, io::SampleFormat::float32,
                    io::Durability::rename_only);
    if (job.fstar)
      io::write_image((out / images(paths.fstar_exr)).string(),
                      io::Image{width, height, 1, result.lensless_fstar}, io::SampleFormat::float32,
                      io::Durability::rename_only);
  }
  for (const auto& crop : crops) {
    const auto& frame = loaded[crop.frame];
    const auto objects =
        kaist::map_to_crop(frame.objects, crop.region, width, height, config.rules);
    io::write_text_atomically(out / crop_paths(frame.files.id, crop.index).annotation,
                              kaist::format_bbgt(objects), io::Durability::rename_only);
  }
}

// The final pass over every finished frame: COCO per split (its info holding the sensor's noise
// under netd), the counts, and the crops per split for the packs.
struct DatasetIndex {
  nlohmann::json counts = nlohmann::json::object();
  std::map<std::string, std::vector<CropRecord>> split_crops;
};

DatasetIndex index_dataset(const SynthJob& job, const std::vector<kaist::FrameFiles>& frames,
                           const std::function<bool(const kaist::FrameFiles&)>& finished,
                           const nlohmann::json& noise_record) {
  std::map<std::string, kaist::CocoBuilder> coco;
  DatasetIndex index;
  const auto bump = [](nlohmann::json& counter, const std::string& key, int by = 1) {
    counter[key] = (counter.contains(key) ? counter[key].get<int>() : 0) + by;
  };
  for (const auto& files : frames) {
    if (!finished(files)) continue;
    const std::string split = files.id.train() ? "train" : "test";
    auto& split_counts = index.counts[split];
    bump(split_counts, "frames");
    bump(split_counts, files.id.day() ? "day_frames" : "night_frames");
    for (int crop = 0; crop < job.crop_total; ++crop) {
      const auto paths = crop_paths(files.id, crop);
      const auto objects = kaist::read_bbgt((job.out / paths.annotation).string());
      const int image_id = coco[split].add_image(images(paths.lensless_png), job.width, job.height,
                                                 {{"visible", images(paths.visible)},
                                                  {"lwir", paths.lwir},
                                                  {"lwir_lensless_exr", images(paths.lensless_exr)},
                                                  {"frame", files.id.key()},
                                                  {"crop", crop},
                                                  {"day", files.id.day()}});
      coco[split].add_objects(image_id, objects);
      int regular = 0;
      for (const auto& object : objects) {
        bump(split_counts["labels_by_category"],
             object.ignore ? object.label + " (ignore)" : object.label);
        regular += kaist::is_regular(object) ? 1 : 0;
      }
      bump(split_counts, "crops");
      bump(split_counts, "labels", regular);
      if (regular > 0) bump(split_counts, "crops_with_labels");
      index.split_crops[split].push_back({files.id, crop});
    }
  }
  for (auto& [split, builder] : coco)
    io::write_text_atomically(
        job.out / "coco" / (split + ".json"),
        builder
            .json("lensless KAIST, " + split, noise_record.is_null()
                                                  ? nlohmann::json()
                                                  : nlohmann::json{{"noise", noise_record}})
            .dump(1));
  return index;
}

// kaist_synth.pack: per split, [N][4][s][r] (visible R, G, B and the lensless reconstruction).
void write_packs(const SynthJob& job, const DatasetIndex& index, const io::Provenance& provenance) {
  const std::size_t n = std::size_t(job.width) * std::size_t(job.height);
  for (const auto& [split, records] : index.split_crops) {
    std::vector<float> pack(records.size() * 4 * n);
    for (std::size_t k = 0; k < records.size(); ++k) {
      const auto paths = crop_paths(records[k].id, records[k].crop);
      const auto rgb = io::read_image((job.out / images(paths.visible)).string());
      const auto decoded = io::read_image((job.out / images(paths.lensless_exr)).string());
      for (std::size_t p = 0; p < n; ++p) {
        for (int channel = 0; channel < 3; ++channel)
          pack[(k * 4 + std::size_t(channel)) * n + p] = rgb.pixels[p * 3 + std::size_t(channel)];
        pack[(k * 4 + 3) * n + p] = decoded.pixels[p];
      }
    }
    io::ArtifactWriter writer((job.out / "pack" / (split + ".h5")).string(), provenance);
    writer.write("/crops", pack,
                 {records.size(), 4, std::uint64_t(job.height), std::uint64_t(job.width)});
    writer.commit();
  }
}

// manifest.json (docs/kaist-synth.md): the dataset's source, cells, noise, counts and state.
nlohmann::json synth_manifest(const std::string& root, int width, int height, double sigma,
                              const DatasetIndex& index, std::size_t made, const BatchesDone& done,
                              const nlohmann::json& state, const nlohmann::json& noise_record,
                              const kaist::SynthConfig& config) {
  nlohmann::json manifest = {{"kaist_root", root},
                             {"cells", {width, height}},
                             {"noise_sigma", sigma},
                             {"splits", index.counts},
                             {"frames_made_this_run", made},
                             {"frames_skipped", done.skipped},
                             {"skipped", done.skipped_frames},
                             {"state", state}};
  if (!noise_record.is_null()) manifest["noise"] = noise_record;
  if (!config.lwir_kelvin.empty())
    manifest["lwir_kelvin"] = {
        {"grey_0_k", config.lwir_kelvin[0]},
        {"grey_255_k", config.lwir_kelvin[1]},
        {"rule",
         "grey linear in temperature between them; scene value by the exact band integral over "
         "F's spectrum on noise.scene's mapping; the lensless PNG back to grey the same way"}};
  return manifest;
}

// What the dataset is made from: F, U* (and F*), the sensor's noise, the KAIST root and the
// output folder.
struct SynthInputs {
  SynthInputs(io::InputArtifact imaging_matrix, io::InputArtifact decoder)
      : f_input(std::move(imaging_matrix)), ustar_input(std::move(decoder)) {}
  io::InputArtifact f_input, ustar_input;
  int width = 0, height = 0;
  std::size_t n = 0;
  std::vector<float> f, fstar;
  std::string fstar_hash;
  recon::NoiseConfig resolved_noise;
  double sigma = 0;
  nlohmann::json noise_record;
  std::string root;
  fs::path out;
};

SynthInputs open_synth_inputs(cli::StageContext& context, const kaist::SynthConfig& config,
                              const recon::NoiseConfig& noise) {
  SynthInputs in{context.open_input("kirchhoff-sim"), context.open_input("bfgs-fit")};
  auto imaging = optics::read_imaging_matrix(in.f_input);
  in.width = imaging.width;
  in.height = imaging.height;
  in.n = imaging.size();
  in.f = std::move(imaging.f);
  if (config.also_fstar) {
    const auto fstar_input = context.open_input("tikhonov");
    in.fstar = recon::read_fstar_artifact(fstar_input, in.width, in.height).fstar;
    in.fstar_hash = fstar_input.record().data_sha256;
  }
  in.resolved_noise = recon::noise_for_imaging_matrix(noise, in.f_input);
  in.sigma = recon::noise_sigma(in.resolved_noise, in.f, in.n);
  in.noise_record = sensor_noise_record(in.resolved_noise, in.f, in.width, in.height);
  in.root = config.kaist_root;
  if (in.root.empty()) {
    context.open_input("kaist-sample");
    in.root = context.output_path("kaist-sample").string();
  }
  in.out =
      config.output_dir.empty() ? context.output_path("kaist-synth") : fs::path(config.output_dir);
  return in;
}

// The LWIR grey as temperature (kaist_synth.lwir_kelvin), on the scene's kelvin mapping
// (noise.scene) over F's recorded spectrum.
std::optional<kaist::GreyKelvin> grey_as_kelvin(const kaist::SynthConfig& config,
                                                const SynthInputs& in) {
  if (config.lwir_kelvin.empty()) return std::nullopt;
  kaist::GreyKelvin grey(
      config.lwir_kelvin[0], config.lwir_kelvin[1], in.resolved_noise.scene,
      optics::read_imaging_matrix_radiometry(in.f_input, "kaist_synth.lwir_kelvin").spectrum);
  logging::log_info(
      "LWIR grey as temperature: 0 = {:g} K, 255 = {:g} K; grey 0.5 ({:g} K) is scene value "
      "{:.4f}",
      config.lwir_kelvin[0], config.lwir_kelvin[1], grey.temperature_of_grey(0.5),
      grey.scene_of_grey(0.5));
  return grey;
}

// Every frame still to make, in batches of kaist_synth.batch; the seconds it took.
double make_frames(const SynthJob& job, const std::vector<kaist::FrameFiles>& todo,
                   BatchesDone& done) {
  const std::size_t batch = std::size_t(job.config->batch);
  logging::ProgressReporter progress("kaist-synth", todo.size(), "frames", 0);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t first = 0; first < todo.size(); first += batch) {
    const std::size_t count = std::min(batch, todo.size() - first);
    make_batch(job,
               {todo.begin() + std::ptrdiff_t(first), todo.begin() + std::ptrdiff_t(first + count)},
               done);
    progress.advance(count);
  }
  progress.finish();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void log_dataset(const DatasetIndex& index, std::size_t made, std::size_t skipped, double seconds,
                 const fs::path& out) {
  logging::log_info("{} frame(s) made in {:.1f} s ({:.1f} frames/s), {} skipped; dataset in {}",
                    made, seconds, double(made) / std::max(seconds, 1e-9), skipped, out.string());
  for (const auto& [split, values] : index.counts.items())
    logging::log_info("  {}: {} frames, {} crops, {} labels ({} crops with labels)", split,
                      values.value("frames", 0), values.value("crops", 0),
                      values.value("labels", 0), values.value("crops_with_labels", 0));
}

}  // namespace

void run_kaist_synth(cli::StageContext& context) {
  const auto config = context.parse("kaist_synth", kaist::parse_synth_config);
  const auto noise = context.parse("noise", recon::parse_noise_config);
  const auto in = open_synth_inputs(context, config, noise);
  const auto frames = select_frames(config, in.root);
  const nlohmann::json state = {{"config_sha256", context.provenance().config_sha256},
                                {"F", in.f_input.record().data_sha256},
                                {"ustar", in.ustar_input.record().data_sha256},
                                {"Fstar", in.fstar_hash},
                                {"kaist_root", fs::absolute(in.root).string()},
                                {"kaist_files", note_kaist_inputs(in.root, frames)}};
  reset_if_changed(in.out, state);

  SynthJob job{&config, in.out, in.width, in.height,
               int(config.crops.empty() ? 2 : config.crops.size() / 4)};
  // A frame is finished when the annotation of its last crop exists (written last).
  const auto finished = [&](const kaist::FrameFiles& files) {
    return fs::exists(in.out / crop_paths(files.id, job.crop_total - 1).annotation);
  };
  std::vector<kaist::FrameFiles> todo;
  for (const auto& files : frames)
    if (!finished(files)) todo.push_back(files);
  logging::log_info("{} frame(s) selected from {}: {} already done, {} to make; noise sigma {:.4g}",
                    frames.size(), in.root, frames.size() - todo.size(), todo.size(), in.sigma);

  // The decoders, for a batch's crops at once.
  const int crop_capacity = config.batch * job.crop_total;
  const auto ustar =
      recon::Reconstructor::ustar(recon::read_ustar_model(in.ustar_input), crop_capacity);
  std::optional<recon::Reconstructor> fstar;
  if (config.also_fstar) fstar = recon::Reconstructor::dense(in.fstar, in.n, crop_capacity);
  const auto grey_kelvin = grey_as_kelvin(config, in);
  kaist::SynthOptics optics;
  optics.measurement = recon::SimulatedCamera(in.f, in.width, in.height, in.sigma, noise.seed);
  optics.ustar = &ustar;
  optics.fstar = fstar ? &*fstar : nullptr;
  optics.lwir_kelvin = grey_kelvin ? &*grey_kelvin : nullptr;
  job.optics = &optics;
  job.fstar = fstar.has_value();
  job.grey_kelvin = optics.lwir_kelvin;

  BatchesDone done;
  const double seconds = make_frames(job, todo, done);
  const auto index = index_dataset(job, frames, finished, in.noise_record);
  if (config.pack) write_packs(job, index, context.provenance());
  const std::size_t made = todo.size() - done.skipped;
  const auto manifest = synth_manifest(in.root, in.width, in.height, in.sigma, index, made, done,
                                       state, in.noise_record, config);
  io::write_text_atomically(in.out / "manifest.json", manifest.dump(1));
  log_dataset(index, made, done.skipped, seconds, in.out);
  schemas::write_kaist_synth_artifact(context.output_path(context.stage().artifact).string(),
                                      manifest, in.out.string(), context.provenance());
}

}  // namespace lwir::stages
