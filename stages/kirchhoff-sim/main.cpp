// Stage `kirchhoff-sim`: the imaging matrix F of the mask in mask.h5 (paper sections 3.3 and 4.4)
// by the fast exact angular-spectrum method, with checkpoints, shards and PSF previews.
#include <filesystem>
#include <numbers>
#include <numeric>

#include "common/cli/log.h"
#include "common/cli/shard.h"
#include "common/cli/stage_main.h"
#include "common/core/code_version.h"
#include "common/core/errors.h"
#include "common/io/image_io.h"
#include "common/optics/imaging_matrix.h"
#include "common/optics/mask_roll.h"

namespace {

using namespace lwir;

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
        context.output_path(preview.name).string(),
        io::upscale_nearest(io::grey_image(values, r, s, 0, peak), std::max(1, 512 / r)),
        io::SampleFormat::uint8);
    const auto tangents = optics::direction_tangents(geometry, direction);
    cli::log_info("PSF {} (tan {:.3f}, {:.3f}): peak {:.4g}, sum {:.4g}", preview.name, tangents[0],
                  tangents[1], peak, std::accumulate(values.begin(), values.end(), 0.0));
  }
}

void run_kirchhoff_sim(cli::StageContext& context) {
  auto geometry_node = context.section("geometry");
  auto spectrum_node = context.section("spectrum");
  auto simulation_node = context.section("simulation");
  const auto geometry_config = optics::parse_geometry_config(geometry_node);
  const auto spectrum_config = optics::parse_spectrum_config(spectrum_node);
  const auto simulation_config = optics::parse_simulation_config(simulation_node);
  const cli::Shard shard = cli::parse_shard(context.option("shard"));
  const std::string merge = context.option("merge");
  if (!merge.empty() && !context.option("shard").empty())
    throw ConfigError("--shard and --merge exclude each other");

  const auto mask = context.open_input("fzp-mask");
  const int cells_x = static_cast<int>(mask.file().int_attribute("/", "cells_x"));
  const int cells_y = static_cast<int>(mask.file().int_attribute("/", "cells_y"));
  const optics::CameraGeometry geometry(geometry_config, cells_x, cells_y);
  // The camera as assembled: the gap may differ from the design (simulation.gap_change_um);
  // the direction grid stays the nominal camera's.
  auto assembled_config = geometry_config;
  assembled_config.mask_distance_um += simulation_config.gap_change_um;
  if (!(assembled_config.mask_distance_um > 0))
    throw ConfigError(fmt::format("{}: simulation.gap_change_um: {} um leaves no gap",
                                  context.config().file_path(), simulation_config.gap_change_um));
  const optics::CameraGeometry assembled(assembled_config, cells_x, cells_y);
  const auto spectral = optics::spectral_nodes(spectrum_config);
  const auto plan = optics::plan_simulation(geometry, simulation_config, spectral);
  const std::size_t directions = std::size_t(cells_x) * cells_y;
  cli::log_info(
      "{}x{} directions, FOV {:.1f} x {:.1f} deg; period {:.2f} x {:.2f} mm; band "
      "{:.1f} deg",
      cells_x, cells_y, geometry.horizontal_fov_deg(), geometry.vertical_fov_deg(),
      plan.period_x_um / 1000, plan.period_y_um / 1000,
      std::asin(plan.band_sin) * 180 / std::numbers::pi);
  for (std::size_t i = 0; i < plan.wavelengths_um.size(); ++i)
    cli::log_info("  lambda {:.3f} um: weight {:.4f}, {} samples per pixel, grid {}x{}",
                  plan.wavelengths_um[i], plan.weights[i], plan.samples_per_pixel[i],
                  plan.period_cells_x * geometry_config.binning * plan.samples_per_pixel[i],
                  plan.period_cells_y * geometry_config.binning * plan.samples_per_pixel[i]);

  optics::ColumnSet set;
  set.cells = directions;  // r x s sensor cells, one per direction
  optics::ImagingMatrixMetadata metadata{&geometry,
                                         &plan,
                                         simulation_config.solid_angle_falloff,
                                         shard.index,
                                         shard.count,
                                         simulation_config.gap_change_um,
                                         simulation_config.mask_roll_deg};
  auto provenance = context.provenance();
  std::string checkpoint_path;  // removed once the output it feeds is committed

  if (!merge.empty()) {
    // Assemble F.h5 from shards made from this same config and mask.
    int count = 0;
    try {
      count = std::stoi(merge);
    } catch (const std::exception&) {
      throw ConfigError(fmt::format("--merge: '{}' is not a shard count", merge));
    }
    set.directions.resize(directions);
    std::iota(set.directions.begin(), set.directions.end(), 0);
    set.columns.assign(directions * set.cells, 0.0f);
    set.done.assign(directions, 0);
    for (int index = 0; index < count; ++index) {
      const std::string path = context.output_path(shard_file(index, count)).string();
      const auto input = io::open_input_artifact(path, "kirchhoff-sim", "F-shard/1",
                                                 provenance.config_sha256, provenance.config_slice);
      optics::add_shard_columns(input, set);
      provenance.inputs.push_back(input.record());
    }
    if (set.done_count() != directions)
      throw RuntimeError(fmt::format("the {} shards hold {} of {} directions", count,
                                     set.done_count(), directions));
    metadata.shard_count = 1;
  } else {
    for (std::size_t d = std::size_t(shard.index); d < directions; d += std::size_t(shard.count))
      set.directions.push_back(d);
    set.columns.assign(set.directions.size() * set.cells, 0.0f);
    set.done.assign(set.directions.size(), 0);
    const std::string output =
        shard.count > 1 ? shard_file(shard.index, shard.count) : context.stage().artifact;
    optics::CheckpointPolicy policy;
    policy.path = context.output_path("." + output + ".checkpoint.h5").string();
    checkpoint_path = policy.path;
    policy.interval_s = simulation_config.checkpoint_interval_s;
    policy.identity =
        provenance.config_sha256 + " " + mask.record().data_sha256 + " " + code_version();
    const std::size_t restored = optics::restore_checkpoint(policy, set);
    if (restored > 0)
      cli::log_info("resuming: {} of {} directions from {}", restored, set.directions.size(),
                    policy.path);
    const auto raster =
        optics::roll_mask(optics::read_mask_raster(mask), simulation_config.mask_roll_deg);
    const optics::SensorSimulator simulator(assembled, raster, plan);
    optics::compute_columns(simulator, geometry, simulation_config.solid_angle_falloff, policy,
                            set);
    if (shard.count > 1) {
      provenance.schema = "F-shard/1";
      optics::write_imaging_matrix(context.output_path(output).string(), set, metadata, provenance);
      std::filesystem::remove(checkpoint_path);
      return;
    }
  }
  write_psf_previews(context, geometry, set);
  optics::write_imaging_matrix(context.output_path(context.stage().artifact).string(), set,
                               metadata, provenance);
  if (!checkpoint_path.empty()) std::filesystem::remove(checkpoint_path);
}

}  // namespace

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "kirchhoff-sim", run_kirchhoff_sim);
}
