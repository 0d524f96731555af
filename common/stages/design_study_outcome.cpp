#include "common/stages/design_study_outcome.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>

#include "common/analysis/design_study.h"
#include "common/analysis/mtf_comparison.h"
#include "common/cli/shard.h"
#include "common/core/errors.h"
#include "common/io/atomic_file.h"
#include "common/io/curve_plot.h"
#include "common/logging/log.h"
#include "common/optics/camera_simulation.h"
#include "common/optics/imaging_matrix.h"
#include "common/optics/mask_artifact.h"
#include "common/optics/radiometry.h"
#include "common/pipeline/stage_registry.h"
#include "common/recon/fstar_artifact.h"
#include "common/recon/reconstructor.h"
#include "common/recon/scenes.h"
#include "common/recon/tikhonov.h"
#include "common/recon/ustar_artifact.h"
namespace lwir::stages {
namespace {

using Clock = std::chrono::steady_clock;

// Mean curve, its MTF50 and the spread of the per-draw MTF50s.
void summarise(const std::vector<analysis::MtfCurve>& curves, analysis::MtfCurve& mean,
               double& spread) {
  mean = curves.front();
  for (std::size_t k = 0; k < mean.mtf.size(); ++k) {
    double sum = 0;
    for (const auto& curve : curves) sum += curve.mtf[k];
    mean.mtf[k] = sum / double(curves.size());
  }
  mean.mtf50 = analysis::mtf_crossing(mean.frequency, mean.mtf, 0.5);
  double average = 0, variance = 0;
  for (const auto& curve : curves) average += curve.mtf50 / double(curves.size());
  for (const auto& curve : curves) variance += std::pow(curve.mtf50 - average, 2);
  spread = curves.size() > 1 ? std::sqrt(variance / double(curves.size() - 1)) : 0;
}

std::vector<double> crop(const std::vector<float>& image, int width, int x0, int y0, int pw,
                         int ph) {
  std::vector<double> patch(std::size_t(pw) * ph);
  for (int y = 0; y < ph; ++y)
    for (int x = 0; x < pw; ++x)
      patch[std::size_t(y) * pw + x] = image[std::size_t(y0 + y) * width + std::size_t(x0 + x)];
  return patch;
}
// The run's whole F when it is there and made for this run (its kirchhoff-sim slice the run's,
// its mask the run's mask.h5, its data intact): its columns are the same bits the column cache
// would give (docs/simulation.md), so they are not simulated again. Not with compare_full_f,
// whose point is to check the cache against F.h5.
std::optional<io::InputArtifact> up_to_date_whole_f(cli::StageContext& context,
                                                    const std::string& run_config,
                                                    const config::RunConfig& run,
                                                    const std::filesystem::path& run_dir,
                                                    const io::InputArtifact& mask) {
  const auto& info = pipeline::stage_info("kirchhoff-sim");
  const auto path = run_dir / info.artifact;
  const auto recorded = io::recorded_config_slice(path);
  if (!recorded) return std::nullopt;
  if (*recorded != run.canonical_slice(info.sections)) {
    logging::log_info("{}: made for another kirchhoff-sim slice: columns from the cache instead",
                      path.string());
    return std::nullopt;
  }
  auto input = context.open_run_input(run_config, run_dir, "kirchhoff-sim");
  const auto made_from = input.record().lineage.find("fzp-mask");
  if (made_from == input.record().lineage.end() || made_from->second != mask.record().data_sha256) {
    logging::log_info("{}: made from another mask.h5: columns from the cache instead",
                      path.string());
    return std::nullopt;
  }
  return input;
}

optics::ColumnSet whole_f_columns(const io::InputArtifact& f_input,
                                  const std::vector<std::uint64_t>& directions) {
  const auto full = optics::read_imaging_matrix(f_input);
  const std::size_t n = full.size();
  optics::ColumnSet set;
  set.cells = n;
  set.directions = directions;
  set.columns = optics::columns_of(full.f, n, directions);
  set.done.assign(directions.size(), 1);
  logging::log_info("{}: {} columns read from the run's whole F", f_input.record().path,
                    directions.size());
  return set;
}
}  // namespace

DesignOutcome study_design(cli::StageContext& context, const analysis::DesignStudyConfig& study,
                           const analysis::MtfStudyConfig& mtf, const std::string& run_config,
                           ColumnShards* shards) {
  const auto start = Clock::now();
  DesignOutcome outcome;
  outcome.run = std::filesystem::path(run_config).stem().string();
  const auto run_dir = std::filesystem::path(study.artifacts_root) / outcome.run;
  auto run = pipeline::load_config(run_config);
  auto noise_node = run.section("noise", "design-study");
  auto tikhonov_node = run.section("tikhonov", "design-study");
  const auto tikhonov = recon::parse_tikhonov_config(tikhonov_node);
  const auto mask = context.open_run_input(run_config, run_dir, "fzp-mask");
  outcome.design = optics::read_mask_summary(mask).design_label();
  const auto description = optics::describe_camera(run, mask, "design-study");
  const auto noise =
      recon::parse_noise_config(noise_node)
          .resolved_for(optics::camera_radiometry(description.geometry, description.spectrum));
  optics::CameraSimulation camera(description, optics::read_mask_raster(mask), run_dir);
  const int w = description.cells_x, h = description.cells_y;
  const std::size_t n = camera.cells();
  outcome.width = w;
  outcome.height = h;
  const auto& geometry = camera.geometry();
  const double step_x = geometry.direction_tangent_x(1) - geometry.direction_tangent_x(0);
  const double step_y = geometry.direction_tangent_y(1) - geometry.direction_tangent_y(0);
  const auto foci = optics::read_mask_foci(mask);
  const double gap_um =
      optics::assembled_gap_um(description.geometry, description.simulation.assembly);

  // Every direction the study needs, computed (or read from the cache) at once.
  std::vector<analysis::GridPoint> optics_points;
  for (const auto& direction : study.directions)
    for (double angle : study.angles_deg)
      optics_points.push_back(analysis::grid_point(angle, direction, w, h, step_x, step_y));
  const auto sampled = analysis::strided_directions(w, h, study.full_scale_stride);
  struct Patch {
    analysis::GridPoint point;
    bool fits = false;
    int x0 = 0, y0 = 0, width = 0;
    std::vector<std::uint64_t> directions;
  };
  std::vector<Patch> patches;
  for (const auto& direction : study.directions)
    for (double angle : study.mtf_angles_deg) {
      Patch patch;
      patch.point = analysis::grid_point(angle, direction, w, h, step_x, step_y);
      // The mtf stage's patch: patch_rows rows, patch_half_width cells each side of the edge.
      const int column = int(std::lround(patch.point.centre_x));
      patch.y0 = int(std::lround(patch.point.centre_y - 0.5 * mtf.patch_rows));
      patch.x0 = std::max(0, column - mtf.patch_half_width);
      const int x1 = std::min(w - 1, column + mtf.patch_half_width);
      patch.width = x1 - patch.x0 + 1;
      patch.fits = patch.y0 >= 0 && patch.y0 + mtf.patch_rows <= h &&
                   column - patch.x0 >= mtf.min_side_cells && x1 - column >= mtf.min_side_cells &&
                   patch.width >= 8;
      if (patch.fits)
        for (int y = 0; y < mtf.patch_rows; ++y)
          for (int x = 0; x < patch.width; ++x)
            patch.directions.push_back(std::uint64_t(patch.y0 + y) * std::uint64_t(w) +
                                       std::uint64_t(patch.x0 + x));
      patches.push_back(patch);
    }
  std::set<std::uint64_t> needed(sampled.begin(), sampled.end());
  for (const auto& point : optics_points)
    if (point.inside) needed.insert(point.nearest);
  for (const auto& patch : patches) needed.insert(patch.directions.begin(), patch.directions.end());
  logging::log_info("{} ({}, {}x{} cells): {} columns of {} needed", outcome.run, outcome.design, w,
                    h, needed.size(), n);
  const auto whole_f = study.compare_full_f
                           ? std::nullopt
                           : up_to_date_whole_f(context, run_config, run, run_dir, mask);
  if (shards && whole_f) return outcome;  // nothing to simulate
  if (shards) {
    std::vector<std::vector<std::uint64_t>> by_shard(std::size_t(shards->shard.count));
    for (auto direction : needed)
      by_shard[shards->next++ % std::uint64_t(shards->shard.count)].push_back(direction);
    if (shards->check_only) {
      for (std::size_t index = 0; index < by_shard.size(); ++index)
        shards->missing[index] += by_shard[index].size() - camera.cached_count(by_shard[index]);
    } else {
      camera.cached_columns(by_shard[std::size_t(shards->shard.index)], &shards->counts);
    }
    return outcome;
  }
  const std::vector<std::uint64_t> wanted(needed.begin(), needed.end());
  outcome.columns_from = whole_f ? "F.h5" : "column cache";
  if (whole_f) outcome.counts.reused = wanted.size();
  const auto set =
      whole_f ? whole_f_columns(*whole_f, wanted) : camera.cached_columns(wanted, &outcome.counts);
  std::map<std::uint64_t, std::size_t> position;
  for (std::size_t k = 0; k < set.directions.size(); ++k) position[set.directions[k]] = k;
  const auto column_of = [&](std::uint64_t direction) {
    const float* begin = set.columns.data() + position.at(direction) * n;
    return std::vector<float>(begin, begin + n);
  };

  for (const auto& point : optics_points) {
    OpticsRow row{point, {}};
    if (point.inside) {
      const auto tangents = optics::direction_tangents(geometry, point.nearest);
      const auto spots =
          analysis::predicted_spot_cells(foci.focus_um, foci.axis, gap_um, geometry.cell_pitch_um(),
                                         w, h, tangents[0], tangents[1]);
      row.optics = analysis::column_optics(column_of(point.nearest), w, h, spots);
    }
    outcome.optics.push_back(row);
  }

  std::vector<float> sampled_columns;
  for (auto direction : sampled) {
    const auto column = column_of(direction);
    sampled_columns.insert(sampled_columns.end(), column.begin(), column.end());
  }
  outcome.full_scale = analysis::estimated_full_scale_signal(sampled_columns, n, sampled.size(), n);
  outcome.sigma =
      study.absolute_sigma > 0 ? study.absolute_sigma : noise.sigma_for(outcome.full_scale);
  const std::size_t centre_cell = std::size_t(h / 2) * std::size_t(w) + std::size_t(w / 2);
  outcome.raw_noise_centre =
      outcome.sigma /
      analysis::estimated_cell_response(sampled_columns, n, sampled.size(), n, centre_cell);
  outcome.kelvin_per_unit = noise.scene.kelvin_per_unit(description.spectrum, 0.0);
  logging::log_info(
      "{}: raw frame noise at the centre {:.4g} scene units = {:.1f} mK (sigma {:.4g})",
      outcome.run, outcome.raw_noise_centre,
      1e3 * outcome.raw_noise_centre * outcome.kelvin_per_unit, outcome.sigma);

  std::optional<recon::Reconstructor> fstar, ustar;
  if (study.compare_full_f) {
    // The whole F of the run: the exact full-scale signal beside the estimate, and the columns
    // of the cache checked against it bit for bit.
    const auto full =
        optics::read_imaging_matrix(context.open_run_input(run_config, run_dir, "kirchhoff-sim"));
    outcome.full_scale_exact = recon::full_scale_signal(full.f, n);
    for (std::size_t k = 0; k < set.directions.size(); ++k)
      for (std::size_t p = 0; p < n; ++p)
        if (set.columns[k * n + p] != full.f[p * n + set.directions[k]])
          throw RuntimeError(fmt::format("{}: column {} differs from {}/F.h5", outcome.run,
                                         set.directions[k], run_dir.string()));
    logging::log_info(
        "{}: full-scale signal {:.5g} exact, {:.5g} estimated (ratio {:.3f}); {} "
        "columns equal to F.h5's",
        outcome.run, outcome.full_scale_exact, outcome.full_scale,
        outcome.full_scale / outcome.full_scale_exact, set.directions.size());
    auto fstar_input = context.open_run_input(run_config, run_dir, "tikhonov");
    fstar = recon::Reconstructor::dense(recon::read_fstar_artifact(fstar_input).fstar, n, 1);
    ustar = recon::Reconstructor::ustar(
        recon::read_ustar_model(context.open_run_input(run_config, run_dir, "bfgs-fit")), 1);
  }
  std::vector<double> mu_relative;
  for (int i = 0; i < tikhonov.mu_points; ++i)
    mu_relative.push_back(tikhonov.mu_relative_min *
                          std::pow(tikhonov.mu_relative_max / tikhonov.mu_relative_min,
                                   double(i) / std::max(1, tikhonov.mu_points - 1)));
  for (std::size_t index = 0; index < patches.size(); ++index) {
    const auto& patch = patches[index];
    MtfRow row;
    row.point = patch.point;
    row.patch_width = patch.width;
    row.patch_rows = mtf.patch_rows;
    if (!patch.fits) {
      row.reason = fmt::format("edge at cell ({:.1f}, {:.1f}) of {}x{}: the patch does not fit",
                               patch.point.centre_x, patch.point.centre_y, w, h);
      outcome.mtf.push_back(row);
      continue;
    }
    const std::size_t size = patch.directions.size();
    std::vector<float> columns;
    columns.reserve(size * n);
    for (auto direction : patch.directions) {
      const auto column = column_of(direction);
      columns.insert(columns.end(), column.begin(), column.end());
    }
    analysis::PatchTikhonov decoder(columns, n, size);
    std::vector<std::vector<double>> scenes;
    for (const auto& scene :
         recon::make_scenes(patch.width, mtf.patch_rows, tikhonov.test_scenes, noise.seed))
      scenes.push_back(scene.values);
    decoder.choose_mu(scenes, outcome.sigma, noise.seed + 1000 + index, mu_relative);
    row.mu_relative = decoder.mu() / std::pow(decoder.largest_singular_value(), 2);
    // The target, dark outside the patch.
    const auto full_scene =
        analysis::slanted_square_scene(w, h, patch.point.centre_x, patch.point.centre_y, mtf);
    std::vector<double> scene(size);
    for (std::size_t k = 0; k < size; ++k) scene[k] = full_scene[patch.directions[k]];
    const auto clean = decoder.forward(scene);
    std::vector<analysis::MtfCurve> oracle_curves, fstar_curves, ustar_curves;
    try {
      for (int r = 0; r < mtf.repeats; ++r) {
        std::mt19937_64 random(noise.seed + 7'919ull * (index + 1) + std::uint64_t(r));
        std::normal_distribution<double> normal(0.0, outcome.sigma);
        std::vector<double> y(clean);
        for (auto& value : y) value += normal(random);
        const auto estimate = decoder.reconstruct(y);
        oracle_curves.push_back(analysis::slanted_edge_mtf(estimate, patch.width, mtf.patch_rows));
        if (fstar) {
          std::vector<float> sensor(y.begin(), y.end()), full(n);
          const std::pair<const recon::Reconstructor*, std::vector<analysis::MtfCurve>*>
              decoders[] = {{&*fstar, &fstar_curves}, {&*ustar, &ustar_curves}};
          for (const auto& [reconstructor, curves] : decoders) {
            reconstructor->apply(sensor.data(), full.data(), 1);
            curves->push_back(analysis::slanted_edge_mtf(
                crop(full, w, patch.x0, patch.y0, patch.width, mtf.patch_rows), patch.width,
                mtf.patch_rows));
          }
        }
      }
    } catch (const analysis::NoEdgeFound& error) {
      row.status = "no edge";
      row.reason = error.what();
      outcome.mtf.push_back(row);
      continue;
    }
    row.status = "measured";
    row.noise_std = decoder.noise_std(std::size_t(mtf.patch_rows / 2) * std::size_t(patch.width) +
                                          std::size_t(std::lround(patch.point.centre_x) - patch.x0),
                                      outcome.sigma);
    summarise(oracle_curves, row.curve, row.mtf50_std);
    if (fstar) {
      analysis::MtfCurve mean;
      double spread = 0;
      summarise(fstar_curves, mean, spread);
      row.fstar_mtf50 = mean.mtf50;
      summarise(ustar_curves, mean, spread);
      row.ustar_mtf50 = mean.mtf50;
    }
    logging::log_info(
        "  {} {:g} deg: MTF50 {:.3f} +- {:.3f} cycles/cell ({:.3f} cycles/deg), mu "
        "{:.2g} s_max^2, NETD {:.0f} mK{}",
        row.point.direction, row.point.angle_deg, row.curve.mtf50, row.mtf50_std,
        row.curve.mtf50 / row.point.degrees_per_cell, row.mu_relative,
        1e3 * row.noise_std * outcome.kelvin_per_unit,
        fstar ? fmt::format("; full F*: {:.3f}, U*: {:.3f}", row.fstar_mtf50, row.ustar_mtf50)
              : std::string());
    outcome.mtf.push_back(row);
  }
  outcome.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  logging::log_info("{}: {:.0f} s, {} columns simulated, {} from the {}; sigma {:.4g}", outcome.run,
                    outcome.seconds, outcome.counts.simulated, outcome.counts.reused,
                    outcome.columns_from, outcome.sigma);
  return outcome;
}

}  // namespace lwir::stages
