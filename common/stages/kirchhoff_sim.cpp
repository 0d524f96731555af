#include "common/stages/kirchhoff_sim.h"

#include <filesystem>
#include <numbers>
#include <numeric>

#include "common/cli/shard.h"
#include "common/core/code_version.h"
#include "common/core/errors.h"
#include "common/io/image_io.h"
#include "common/logging/log.h"
#include "common/optics/camera_simulation.h"
#include "common/optics/direction_selection.h"
#include "common/optics/imaging_matrix.h"

namespace lwir::stages {
namespace {

std::string shard_file(int index, int count) {
  return fmt::format("F.shard-{}-of-{}.h5", index, count);
}

// PSF previews: F's columns at normal incidence, near 45 degrees along x, and the corner.
void write_psf_previews(cli::StageContext& context, const optics::CameraGeometry& geometry,
                        const optics::ColumnSet& set) {
  const int r = geometry.width_cells(), s = geometry.height_cells();
  int index_45 = (r - 1) / 2;
  for (int ix = 0; ix < r; ++ix)
    if (std::abs(geometry.direction_tangent_x(ix) - 1.0) <
        std::abs(geometry.direction_tangent_x(index_45) - 1.0))
      index_45 = ix;
  const struct {
    const char* name;
    int ix, iy;
  } previews[] = {{"psf_0deg.png", (r - 1) / 2, (s - 1) / 2},
                  {"psf_45deg.png", index_45, (s - 1) / 2},
                  {"psf_corner.png", 0, 0}};
  for (const auto& preview : previews) {
    const std::size_t direction = std::size_t(preview.iy) * r + preview.ix;
    const float* column = set.columns.data() + direction * set.cells;
    const std::vector<float> values(column, column + set.cells);
    const float peak = *std::max_element(values.begin(), values.end());
    io::write_image(
        context.side_output(preview.name).string(),
        io::upscale_nearest(io::grey_image(values, r, s, 0, peak), std::max(1, 512 / r)),
        io::SampleFormat::uint8);
    const auto tangents = optics::direction_tangents(geometry, direction);
    logging::log_info("PSF {} (tan {:.3f}, {:.3f}): peak {:.4g}, sum {:.4g}", preview.name,
                      tangents[0], tangents[1], peak,
                      std::accumulate(values.begin(), values.end(), 0.0));
  }
}

// Reads the N shards of this config and mask into `set` (when given; otherwise only checks them)
// and returns those a merge cannot use, with why: missing, unreadable or damaged, made from
// another config or mask, with other FFT plans than the first usable shard, or holding other
// directions than d mod N = I.
std::vector<cli::UnusableShard> collect_shards(cli::StageContext& context, int count,
                                               std::size_t directions,
                                               const std::string& mask_sha256,
                                               io::Provenance& provenance,
                                               std::string& wisdom_sha256, optics::ColumnSet* set) {
  std::vector<cli::UnusableShard> problems;
  wisdom_sha256.clear();
  for (int index = 0; index < count; ++index) {
    const std::string path = context.output_path(shard_file(index, count)).string();
    if (!std::filesystem::exists(path)) {
      problems.push_back({index, path + ": missing (the task failed or never ran)"});
      continue;
    }
    try {
      const auto input = io::open_input_artifact(path, "kirchhoff-sim", "F-shard/1",
                                                 provenance.config_sha256, provenance.config_slice);
      const auto& lineage = input.record().lineage;
      const auto mask = lineage.find("fzp-mask");
      if (mask == lineage.end() || mask->second != mask_sha256)
        throw RuntimeError(path + ": made from another mask.h5");
      const auto wisdom = input.file().has_attribute("/", "fft_wisdom_sha256")
                              ? input.file().string_attribute("/", "fft_wisdom_sha256")
                              : std::string();
      if (wisdom_sha256.empty()) wisdom_sha256 = wisdom;
      if (wisdom != wisdom_sha256)
        throw RuntimeError(
            fmt::format("{}: computed with other FFT plans (wisdom {}) than the "
                        "other shards ({})",
                        path, wisdom.substr(0, 12), wisdom_sha256.substr(0, 12)));
      const auto held = input.read<std::uint64_t>("/direction_index", {0}).data;
      std::size_t expected = 0;
      for (std::size_t d = std::size_t(index); d < directions; d += std::size_t(count)) ++expected;
      bool owned = held.size() == expected;
      for (std::size_t k = 0; owned && k < held.size(); ++k)
        owned = held[k] == std::size_t(index) + k * std::size_t(count);
      if (!owned)
        throw RuntimeError(fmt::format("{}: holds {} directions, not the {} of shard {}/{}", path,
                                       held.size(), expected, index, count));
      if (set) optics::add_shard_columns(input, *set);
      provenance.inputs.push_back(input.record());
    } catch (const RuntimeError& error) {
      problems.push_back({index, error.what()});
    }
  }
  return problems;
}

// Assembles F.h5 from the N shards of this config and mask, all made with the same FFT plans;
// refuses, naming every unusable shard, when any is missing or foreign.
optics::ColumnSet merge_shards(cli::StageContext& context, int count, std::size_t directions,
                               const std::string& mask_sha256, io::Provenance& provenance,
                               std::string& wisdom_sha256) {
  optics::ColumnSet set;
  set.cells = directions;
  set.directions.resize(directions);
  std::iota(set.directions.begin(), set.directions.end(), 0);
  set.columns.assign(directions * set.cells, 0.0f);
  set.done.assign(directions, 0);
  const auto problems =
      collect_shards(context, count, directions, mask_sha256, provenance, wisdom_sha256, &set);
  if (!problems.empty()) {
    std::string reasons;
    for (const auto& problem : problems) reasons += "\n  " + problem.reason;
    throw RuntimeError(
        fmt::format("cannot merge: {} of {} shards unusable (indices {}); rerun "
                    "them with --shard I/{}:{}",
                    problems.size(), count, cli::shard_indices(problems), count, reasons));
  }
  if (set.done_count() != directions)
    throw RuntimeError(
        fmt::format("the {} shards hold {} of {} directions", count, set.done_count(), directions));
  return set;
}

}  // namespace

namespace {

// The stage's options, checked against each other before any work.
struct SimulationOptions {
  cli::Shard shard;
  bool shard_given = false;
  std::string merge, check, selection;
  std::filesystem::path columns_output;  // --output of --directions
};

SimulationOptions read_options(cli::StageContext& context) {
  SimulationOptions options;
  options.shard = cli::parse_shard(context.option("shard"));
  options.shard_given = !context.option("shard").empty();
  options.merge = context.option("merge");
  options.check = context.option("check-shards");
  options.selection = context.option("directions");
  const std::string output_option = context.option("output");
  if (!options.merge.empty() && options.shard_given)
    throw ConfigError("--shard and --merge exclude each other");
  if (!options.selection.empty() && (!options.merge.empty() || options.shard_given))
    throw ConfigError("--directions excludes --shard and --merge");
  if (options.selection.empty() != output_option.empty())
    throw ConfigError("--directions and --output go together (the chosen columns' file)");
  // A bad --output is refused before any work, and never replaces an artifact of the run.
  if (!options.selection.empty())
    options.columns_output = context.option_output_file("output", "F-columns/1");
  return options;
}

// --check-shards N: which shards a merge could not use (indices on stdout, why on stderr).
void check_shards(cli::StageContext& context, const SimulationOptions& options,
                  const io::InputArtifact& mask) {
  if (!options.merge.empty() || options.shard_given || !options.selection.empty())
    throw ConfigError("--check-shards excludes --shard, --merge and --directions");
  const int count = cli::parse_shard_count("check-shards", options.check);
  auto provenance = context.provenance();
  std::string wisdom_sha256;
  const auto camera = optics::describe_camera(context.config(), mask, "kirchhoff-sim");
  const std::size_t directions = std::size_t(camera.cells_x) * std::size_t(camera.cells_y);
  cli::print_unusable_shards(collect_shards(context, count, directions, mask.record().data_sha256,
                                            provenance, wisdom_sha256, nullptr),
                             count);
}

void log_plan(const optics::CameraDescription& description,
              const optics::CameraSimulation& camera) {
  const auto& geometry = camera.geometry();
  const auto& plan = camera.plan();
  logging::log_info(
      "{}x{} directions, FOV {:.1f} x {:.1f} deg; period {:.2f} x {:.2f} mm; band "
      "{:.1f} deg",
      description.cells_x, description.cells_y, geometry.horizontal_fov_deg(),
      geometry.vertical_fov_deg(), plan.period_x_um / 1000, plan.period_y_um / 1000,
      std::asin(plan.band_sin) * 180 / std::numbers::pi);
  for (std::size_t i = 0; i < plan.wavelengths_um.size(); ++i)
    logging::log_info(
        "  lambda {:.3f} um: weight {:.4f}, {} samples per pixel, grid {}x{}",
        plan.wavelengths_um[i], plan.weights[i], plan.samples_per_pixel[i],
        plan.period_cells_x * description.geometry.binning * plan.samples_per_pixel[i],
        plan.period_cells_y * description.geometry.binning * plan.samples_per_pixel[i]);
}

// --directions: the chosen columns, through the run's column cache, into --output.
void write_chosen_columns(cli::StageContext& context, const SimulationOptions& options,
                          optics::CameraSimulation& camera, optics::ImagingMatrixMetadata metadata,
                          io::Provenance provenance) {
  const auto& description = camera.description();
  const auto chosen = optics::parse_direction_selection(options.selection, description.cells_x,
                                                        description.cells_y);
  logging::log_info("{} chosen directions into {}", chosen.size(), options.columns_output.string());
  optics::ColumnCounts counts;
  const auto set = camera.cached_columns(chosen, &counts);
  logging::log_info("{} columns from {}, {} simulated", counts.reused,
                    (context.artifact_dir() / "column_cache").string(), counts.simulated);
  provenance.schema = "F-columns/1";
  metadata.fft_wisdom_sha256 = camera.wisdom_sha256();
  optics::write_imaging_matrix(options.columns_output.string(), set, metadata, provenance);
}

// What this process writes: F.h5, or its shard's file.
std::string output_name(cli::StageContext& context, const SimulationOptions& options) {
  return options.shard.count > 1 ? shard_file(options.shard.index, options.shard.count)
                                 : context.stage().artifact;
}

// This process's columns (all of F, or one shard's), resumed from and checkpointed into
// .<output>.checkpoint.h5 (its paths, with any checkpoint of another identity kept aside, go into
// `checkpoint_paths`, to be removed once the output is committed).
optics::ColumnSet compute_columns(cli::StageContext& context, const SimulationOptions& options,
                                  optics::CameraSimulation& camera, const io::InputArtifact& mask,
                                  const io::Provenance& provenance,
                                  optics::ImagingMatrixMetadata& metadata,
                                  std::vector<std::string>& checkpoint_paths) {
  const auto& shard = options.shard;
  const std::size_t directions = camera.cells();
  optics::ColumnSet set;
  set.cells = directions;  // r x s sensor cells, one per direction
  for (std::size_t d = std::size_t(shard.index); d < directions; d += std::size_t(shard.count))
    set.directions.push_back(d);
  set.columns.assign(set.directions.size() * set.cells, 0.0f);
  set.done.assign(set.directions.size(), 0);
  const std::string output = output_name(context, options);
  optics::CheckpointPolicy policy;
  policy.path = context.output_path("." + output + ".checkpoint.h5").string();
  checkpoint_paths = {policy.path, policy.stale_path()};
  policy.interval_s = camera.description().simulation.checkpoint_interval_s;
  metadata.fft_wisdom_sha256 = camera.wisdom_sha256();
  policy.identity = {{"config slice", provenance.config_sha256},
                     {"mask", mask.record().data_sha256},
                     {"code version", code_version()},
                     {"FFT wisdom", metadata.fft_wisdom_sha256}};
  const std::size_t restored = optics::restore_checkpoint(policy, set);
  if (restored > 0)
    logging::log_info("resuming: {} of {} directions from {}", restored, set.directions.size(),
                      policy.path);
  camera.compute(set, policy);
  return set;
}

}  // namespace

void run_kirchhoff_sim(cli::StageContext& context) {
  const auto options = read_options(context);
  const auto mask = context.open_input("fzp-mask");
  if (!options.check.empty()) return check_shards(context, options, mask);
  const auto description = optics::describe_camera(context.config(), mask, "kirchhoff-sim");
  optics::CameraSimulation camera(description, optics::read_mask_raster(mask),
                                  context.artifact_dir());
  log_plan(description, camera);
  const auto& simulation_config = description.simulation;
  optics::ImagingMatrixMetadata metadata{&camera.geometry(),
                                         &camera.plan(),
                                         simulation_config.solid_angle_falloff,
                                         options.shard.index,
                                         options.shard.count,
                                         simulation_config.assembly.gap_change_um,
                                         simulation_config.assembly.roll_deg,
                                         ""};
  auto provenance = context.provenance();
  if (!options.selection.empty())
    return write_chosen_columns(context, options, camera, metadata, provenance);

  optics::ColumnSet set;
  std::vector<std::string> checkpoint_paths;
  if (!options.merge.empty()) {
    set = merge_shards(context, cli::parse_shard_count("merge", options.merge), camera.cells(),
                       mask.record().data_sha256, provenance, metadata.fft_wisdom_sha256);
    metadata.shard_count = 1;
  } else {
    set = compute_columns(context, options, camera, mask, provenance, metadata, checkpoint_paths);
    if (options.shard.count > 1) {
      provenance.schema = "F-shard/1";
      optics::write_imaging_matrix(context.output_path(output_name(context, options)).string(), set,
                                   metadata, provenance);
      for (const auto& path : checkpoint_paths) std::filesystem::remove(path);
      return;
    }
  }
  write_psf_previews(context, camera.geometry(), set);
  optics::write_imaging_matrix(context.output_path(context.stage().artifact).string(), set,
                               metadata, provenance);
  for (const auto& path : checkpoint_paths) std::filesystem::remove(path);
}

}  // namespace lwir::stages
