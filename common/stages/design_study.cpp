#include "common/stages/design_study.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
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
#include "common/pipeline/stage_registry.h"
#include "common/recon/reconstructor.h"
#include "common/recon/scenes.h"
#include "common/recon/tikhonov.h"
#include "common/stages/bfgs_fit.h"
#include "common/stages/tikhonov.h"

namespace lwir::stages {
namespace {

using Clock = std::chrono::steady_clock;

struct OpticsRow {
  analysis::GridPoint point;
  analysis::ColumnOptics optics;
};

struct MtfRow {
  analysis::GridPoint point;
  std::string status = "outside field of view", reason;
  int patch_width = 0, patch_rows = 0;
  double mu_relative = 0;
  analysis::MtfCurve curve;  // mean over the draws (oracle Tikhonov)
  double mtf50_std = 0;
  double fstar_mtf50 = 0, ustar_mtf50 = 0;  // compare_full_f only, cycles per cell
};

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

struct DesignOutcome {
  std::string design, run;
  int width = 0, height = 0;
  std::vector<OpticsRow> optics;
  std::vector<MtfRow> mtf;
  double sigma = 0, full_scale = 0, full_scale_exact = 0, seconds = 0;
  optics::ColumnCounts counts;
};

// `--shard I/N` and `--check-shards N`: the study's columns, numbered k over all runs in order,
// spread so that a process computes (into each run's column cache) those with k mod N = I, or
// counts per shard what the caches lack; no scores.
struct ColumnShards {
  cli::Shard shard;
  bool check_only = false;
  std::uint64_t next = 0;
  std::vector<std::size_t> missing;  // per shard, with check_only
  optics::ColumnCounts counts;
};

DesignOutcome study_design(cli::StageContext& context, const analysis::DesignStudyConfig& study,
                           const analysis::MtfStudyConfig& mtf, const std::string& run_config,
                           ColumnShards* shards = nullptr) {
  const auto start = Clock::now();
  DesignOutcome outcome;
  outcome.run = std::filesystem::path(run_config).stem().string();
  const auto run_dir = std::filesystem::path(study.artifacts_root) / outcome.run;
  auto run = pipeline::load_config(run_config);
  auto noise_node = run.section("noise", "design-study");
  auto tikhonov_node = run.section("tikhonov", "design-study");
  const auto noise = recon::parse_noise_config(noise_node);
  const auto tikhonov = recon::parse_tikhonov_config(tikhonov_node);
  const auto mask = context.open_run_input(run_config, run_dir, "fzp-mask");
  outcome.design = optics::read_mask_summary(mask).kind;
  const auto description = optics::describe_camera(run, mask, "design-study");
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
      description.geometry.mask_distance_um + description.simulation.gap_change_um;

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
  const auto set = camera.cached_columns(std::vector<std::uint64_t>(needed.begin(), needed.end()),
                                         &outcome.counts);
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
  outcome.sigma = noise.relative_sigma * outcome.full_scale;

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
    fstar = recon::Reconstructor::dense(stages::read_fstar_artifact(fstar_input).fstar, n, 1);
    ustar = recon::Reconstructor::ustar(
        stages::read_ustar_model(context.open_run_input(run_config, run_dir, "bfgs-fit")), 1);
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
    } catch (const std::invalid_argument& error) {
      row.status = "no edge";
      row.reason = error.what();
      outcome.mtf.push_back(row);
      continue;
    }
    row.status = "measured";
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
        "{:.2g} s_max^2{}",
        row.point.direction, row.point.angle_deg, row.curve.mtf50, row.mtf50_std,
        row.curve.mtf50 / row.point.degrees_per_cell, row.mu_relative,
        fstar ? fmt::format("; full F*: {:.3f}, U*: {:.3f}", row.fstar_mtf50, row.ustar_mtf50)
              : std::string());
    outcome.mtf.push_back(row);
  }
  outcome.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  logging::log_info("{}: {:.0f} s, {} columns simulated, {} from the cache; sigma {:.4g}",
                    outcome.run, outcome.seconds, outcome.counts.simulated, outcome.counts.reused,
                    outcome.sigma);
  return outcome;
}

io::CurvePlot angle_axes(const std::string& title, const std::string& y_label) {
  io::CurvePlot panel;
  panel.title = title;
  panel.x_label = "incidence angle (deg)";
  panel.y_label = y_label;
  panel.x_max = 45;
  panel.y_max = 0;
  panel.legend_text_scale = 0.6;
  panel.legend_outside = true;
  return panel;
}

}  // namespace

void run_design_study(cli::StageContext& context) {
  const auto study = context.parse("design_study", analysis::parse_design_study_config);
  const auto mtf = context.parse("mtf", analysis::parse_mtf_config);
  const std::string check = context.option("check-shards");
  const cli::Shard shard = cli::parse_shard(context.option("shard"));
  if (!check.empty() || shard.count > 1) {
    if (!check.empty() && shard.count > 1)
      throw ConfigError("--shard and --check-shards exclude each other");
    ColumnShards shards;
    shards.check_only = !check.empty();
    shards.shard =
        shards.check_only ? cli::Shard{0, cli::parse_shard_count("check-shards", check)} : shard;
    shards.missing.assign(std::size_t(shards.shard.count), 0);
    for (const auto& run : study.runs) study_design(context, study, mtf, run, &shards);
    if (!shards.check_only) {
      logging::log_info(
          "shard {}/{}: {} columns simulated, {} from the column caches; run without --shard to "
          "score",
          shard.index, shard.count, shards.counts.simulated, shards.counts.reused);
      return;
    }
    cli::print_unusable_shards(cli::shards_missing_columns(shards.missing, "the caches"),
                               shards.shard.count);
    return;
  }
  std::vector<DesignOutcome> outcomes;
  for (const auto& run : study.runs) outcomes.push_back(study_design(context, study, mtf, run));

  // Optics: one PNG per metric, every design and direction.
  struct Metric {
    const char* file;
    const char* title;
    const char* y_label;
    double analysis::ColumnOptics::*value;
  };
  const Metric metrics[] = {
      {"design_spot_power.png", "Focal-spot power", "power per spot cell (unit-wave cells)",
       &analysis::ColumnOptics::spot_power},
      {"design_background.png", "Diffuse background", "median cell power (unit-wave cells)",
       &analysis::ColumnOptics::background},
      {"design_modulation.png", "Modulation depth", "spot - background (unit-wave cells)",
       &analysis::ColumnOptics::modulation},
      {"design_spot_fraction.png", "Fraction of the column's power in the spots", "fraction (1)",
       &analysis::ColumnOptics::spot_fraction}};
  for (const auto& metric : metrics) {
    auto panel = angle_axes(metric.title, metric.y_label);
    for (const auto& outcome : outcomes)
      for (const auto& direction : study.directions) {
        io::Curve curve{
            fmt::format("{} {}", outcome.design, direction), {}, {}, direction == "diagonal"};
        for (const auto& row : outcome.optics)
          if (row.point.direction == direction && row.point.inside) {
            curve.x.push_back(row.point.angle_deg);
            curve.y.push_back(row.optics.*metric.value);
            panel.y_max = std::max(panel.y_max, 1.1 * row.optics.*metric.value);
          }
        if (!curve.x.empty()) panel.curves.push_back(curve);
      }
    if (panel.y_max <= 0) panel.y_max = 1;
    io::write_curve_plots(context.output_path(metric.file).string(), {panel}, 1, 1000, 600);
  }

  // MTF: one panel per design and MTF50 against angle; the claims on the oracle MTF50s.
  std::vector<io::CurvePlot> panels;
  auto mtf50_panel = angle_axes("Optics-limited MTF50", "MTF50 (cycles per degree)");
  std::vector<analysis::DesignResult> designs;
  std::string csv =
      "design,run,kind,direction,angle_deg,status,spots,spot_power,background,modulation,"
      "spot_fraction,mtf50_cycles_per_cell,mtf50_std_cycles_per_cell,mtf50_cycles_per_degree,"
      "mu_relative,full_fstar_mtf50_cycles_per_cell,full_ustar_mtf50_cycles_per_cell\n";
  nlohmann::json designs_json = nlohmann::json::array();
  for (const auto& outcome : outcomes) {
    auto panel = io::mtf_curve_axes(
        fmt::format("{} ({}x{} cells)", outcome.design, outcome.width, outcome.height));
    analysis::DesignResult design{outcome.design, outcome.run, {}};
    std::map<std::string, io::Curve> mtf50_curves;
    nlohmann::json optics_json = nlohmann::json::array(), mtf_json = nlohmann::json::array();
    for (const auto& row : outcome.optics) {
      csv += fmt::format("{},{},optics,{},{:g},{},{},{:.6g},{:.6g},{:.6g},{:.6g},,,,,,\n",
                         outcome.design, outcome.run, row.point.direction, row.point.angle_deg,
                         row.point.inside ? "measured" : "outside field of view", row.optics.spots,
                         row.optics.spot_power, row.optics.background, row.optics.modulation,
                         row.optics.spot_fraction);
      optics_json.push_back({{"direction", row.point.direction},
                             {"angle_deg", row.point.angle_deg},
                             {"inside", row.point.inside},
                             {"spots", row.optics.spots},
                             {"spot_power", row.optics.spot_power},
                             {"background", row.optics.background},
                             {"modulation", row.optics.modulation},
                             {"spot_fraction", row.optics.spot_fraction}});
    }
    for (const auto& row : outcome.mtf) {
      const bool measured = row.status == "measured";
      const double per_degree = measured ? row.curve.mtf50 / row.point.degrees_per_cell : 0;
      csv += fmt::format("{},{},mtf,{},{:g},{},,,,,,{:.4f},{:.4f},{:.4f},{:.3g},{:.4f},{:.4f}\n",
                         outcome.design, outcome.run, row.point.direction, row.point.angle_deg,
                         row.status, row.curve.mtf50, row.mtf50_std, per_degree, row.mu_relative,
                         row.fstar_mtf50, row.ustar_mtf50);
      mtf_json.push_back({{"direction", row.point.direction},
                          {"angle_deg", row.point.angle_deg},
                          {"status", row.status},
                          {"reason", row.reason},
                          {"patch", {row.patch_width, row.patch_rows}},
                          {"mu_relative", row.mu_relative},
                          {"mtf50_cycles_per_cell", row.curve.mtf50},
                          {"mtf50_std_cycles_per_cell", row.mtf50_std},
                          {"mtf50_cycles_per_degree", per_degree},
                          {"full_fstar_mtf50_cycles_per_cell", row.fstar_mtf50},
                          {"full_ustar_mtf50_cycles_per_cell", row.ustar_mtf50},
                          {"frequency_cycles_per_cell", row.curve.frequency},
                          {"mtf", row.curve.mtf}});
      design.points.push_back({row.point.direction, row.point.angle_deg, measured, row.curve.mtf50,
                               per_degree, row.mtf50_std});
      if (!measured) continue;
      const bool diagonal = row.point.direction == "diagonal";
      panel.curves.push_back({fmt::format("{} {:g} deg", row.point.direction, row.point.angle_deg),
                              row.curve.frequency, row.curve.mtf, diagonal});
      auto& curve = mtf50_curves[row.point.direction];
      curve.label = fmt::format("{} {}", outcome.design, row.point.direction);
      curve.dashed = diagonal;
      curve.x.push_back(row.point.angle_deg);
      curve.y.push_back(per_degree);
      mtf50_panel.y_max = std::max(mtf50_panel.y_max, 1.1 * per_degree);
    }
    for (auto& entry : mtf50_curves) mtf50_panel.curves.push_back(entry.second);
    panels.push_back(panel);
    designs.push_back(design);
    designs_json.push_back({{"design", outcome.design},
                            {"run", outcome.run},
                            {"cells", {outcome.width, outcome.height}},
                            {"full_scale_signal_estimate", outcome.full_scale},
                            {"full_scale_signal_exact", outcome.full_scale_exact},
                            {"noise_sigma", outcome.sigma},
                            {"seconds", outcome.seconds},
                            {"columns_simulated", outcome.counts.simulated},
                            {"columns_reused", outcome.counts.reused},
                            {"optics", optics_json},
                            {"mtf", mtf_json}});
  }
  if (mtf50_panel.y_max <= 0) mtf50_panel.y_max = 1;
  panels.push_back(mtf50_panel);
  analysis::MtfComparisonConfig claims_config;
  claims_config.uniformity_max_over_min = study.uniformity_max_over_min;
  claims_config.large_angle_deg = study.large_angle_deg;
  claims_config.max_relative_spread = study.max_relative_spread;
  const auto claims = analysis::check_paper_claims(designs, claims_config);
  for (const auto& claim : claims)
    logging::log_info("{}: {} ({})", claim.claim, claim.verdict, claim.evidence);
  const nlohmann::json document = {{"designs", designs_json},
                                   {"claims", analysis::claims_to_json(claims)}};
  io::write_text_atomically(context.side_output("design_study.json"), document.dump(1));
  io::write_text_atomically(context.side_output("design_study.csv"), csv);
  io::write_curve_plot_grid(context.side_output("design_mtf.png").string(), panels);
  write_design_study_artifact(context.output_path(context.stage().artifact).string(), document,
                              context.provenance());
}

void write_design_study_artifact(const std::string& path, const nlohmann::json& table,
                                 const io::Provenance& provenance) {
  io::ArtifactWriter writer(path, provenance);
  io::write_json_attribute(writer, "table", table);
  writer.commit();
}

nlohmann::json read_design_study_table(const io::InputArtifact& input) {
  return io::read_json_attribute(input, "table", {"designs", "claims"});
}

}  // namespace lwir::stages
