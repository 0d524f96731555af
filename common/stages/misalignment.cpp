#include "common/stages/misalignment.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <random>

#include "common/analysis/misalignment_study.h"
#include "common/cli/shard.h"
#include "common/core/code_version.h"
#include "common/core/sha256.h"
#include "common/io/atomic_file.h"
#include "common/io/curve_plot.h"
#include "common/logging/log.h"
#include "common/optics/camera_simulation.h"
#include "common/optics/imaging_matrix.h"
#include "common/optics/mask_artifact.h"
#include "common/recon/cw_ssim.h"
#include "common/recon/reconstructor.h"
#include "common/recon/scenes.h"
#include "common/recon/temperature_scores.h"
#include "common/recon/tikhonov.h"
#include "common/recon/ustar_artifact.h"
#include "common/schemas/table_artifacts.h"

namespace lwir::stages {

namespace {

// One panel of paper Fig. 10: CW-SSIM against the error, with the tolerance level.
io::CurvePlot tolerance_panel(const analysis::ToleranceCurve& curve, double tolerance_level) {
  const auto& parameter = curve.parameter;
  io::CurvePlot panel;
  const std::string axis = parameter == "offset_um"       ? "lateral mask shift (um)"
                           : parameter == "gap_change_um" ? "gap change (um)"
                                                          : "mask roll (degrees)";
  panel.title = "CW-SSIM against " + (parameter == "offset_um" ? std::string("mask shift")
                                                               : axis.substr(0, axis.find(" (")));
  panel.x_label = axis;
  panel.legend_text_scale = 0.8;
  panel.y_label = "CW-SSIM";
  panel.x_min = curve.values.front();
  panel.x_max =
      curve.values.back() > curve.values.front() ? curve.values.back() : curve.values.front() + 1;
  panel.y_min = 0;
  panel.y_max = 1.45;  // headroom: the legend sits above the curves, which start at 1
  panel.curves = {{"nominal U*", curve.values, curve.cw_ssim, false},
                  {fmt::format("tolerance {}", tolerance_level),
                   {panel.x_min, panel.x_max},
                   {tolerance_level, tolerance_level},
                   true}};
  return panel;
}

}  // namespace

void run_misalignment(cli::StageContext& context) {
  const auto config = context.parse("misalignment", analysis::parse_misalignment_config);
  const auto noise = context.parse("noise", recon::parse_noise_config);
  const auto mask = context.open_input("fzp-mask");
  const auto nominal_camera = optics::describe_camera(context.config(), mask, "misalignment");
  const int w = nominal_camera.cells_x, h = nominal_camera.cells_y;
  const std::size_t n = std::size_t(w) * h;
  const auto raster = optics::read_mask_raster(mask);
  const auto f_input = context.open_input("kirchhoff-sim");
  const auto nominal_f = optics::read_imaging_matrix(f_input).f;
  const auto ustar =
      recon::Reconstructor::ustar(recon::read_ustar_model(context.open_input("bfgs-fit")), 1);
  const double sigma =
      recon::noise_sigma(recon::noise_for_imaging_matrix(noise, f_input), nominal_f, n);
  // The lace covers a centred patch of directions (the whole grid by default), dark around it:
  // each perturbed camera needs only that patch's columns (docs/studies.md).
  const auto patch = analysis::centred_patch(config, w, h, context.config().file_path());
  const auto target = recon::lace_target(patch.width, patch.height);
  // One noise draw of the nominal camera, the same through every perturbed one.
  const recon::SimulatedCamera nominal(nominal_f, w, h, sigma, noise.seed);
  std::vector<float> noise_draw(n, 0.0f);
  nominal.add_noise(noise_draw.data(), noise.seed + 71);
  // y = F_P x_P + noise for the patch's columns [|P|][n]; the same scene and noise draw through
  // every camera; CW-SSIM is scored on the patch.
  const auto reconstruct = [&](const std::vector<float>& columns) {
    std::vector<double> clean(n, 0.0);
    for (std::size_t k = 0; k < patch.directions.size(); ++k)
      for (std::size_t p = 0; p < n; ++p) clean[p] += double(columns[k * n + p]) * target[k];
    std::vector<float> sensor(n), scene(n);
    for (std::size_t p = 0; p < n; ++p) sensor[p] = float(clean[p]) + noise_draw[p];
    ustar.apply(sensor.data(), scene.data(), 1);
    std::vector<double> cropped;
    for (auto direction : patch.directions) cropped.push_back(scene[direction]);
    return cropped;
  };
  const auto nominal_columns = optics::columns_of(nominal_f, n, patch.directions);
  const auto reference = reconstruct(nominal_columns);
  // In kelvin: the lace as a temperature map on the scene's mapping (noise.scene), each
  // perturbed camera's reconstruction scored against the nominal one's and against the truth.
  const recon::TemperatureMap kelvin(noise.scene, nominal_camera.spectrum);

  struct Sweep {
    std::string parameter;
    const std::vector<double>* values;
    double optics::Assembly::*key;
  };
  const Sweep sweeps[] = {
      {"offset_um", &config.offsets_um, &optics::Assembly::offset_x_um},
      {"gap_change_um", &config.gap_changes_um, &optics::Assembly::gap_change_um},
      {"roll_deg", &config.rolls_deg, &optics::Assembly::roll_deg}};
  // Each perturbed camera's patch columns come through the run's column cache (keyed by the
  // camera, its perturbation, the mask data, the code version and the FFT plans), so a rerun or
  // a changed tolerance level simulates nothing, and `--shard I/N` spreads the perturbations
  // over processes or machines that share the artifact directory.
  const cli::Shard shard = cli::parse_shard(context.option("shard"));
  std::uint64_t perturbation = 0;
  optics::ColumnCounts counts;
  const auto perturbed_columns = [&](const Sweep& sweep, double value) {
    auto camera = nominal_camera;
    camera.simulation.assembly.*sweep.key = value;
    optics::CameraSimulation simulation(camera, raster, context.artifact_dir());
    const auto simulated_before = counts.simulated;
    auto set = simulation.cached_columns(patch.directions, &counts);
    logging::log_info("{} = {:g}: {} columns simulated", sweep.parameter, value,
                      counts.simulated - simulated_before);
    return std::move(set.columns);
  };
  if (const std::string check = context.option("check-shards"); !check.empty()) {
    // The shards of N whose perturbed cameras the cache does not fully hold: indices on stdout.
    const int count = cli::parse_shard_count("check-shards", check);
    std::vector<std::size_t> missing(std::size_t(count), 0);
    for (const auto& sweep : sweeps)
      for (double value : *sweep.values) {
        if (value == 0) continue;
        auto camera = nominal_camera;
        camera.simulation.assembly.*sweep.key = value;
        optics::CameraSimulation simulation(camera, raster, context.artifact_dir());
        const std::size_t absent =
            patch.directions.size() - simulation.cached_count(patch.directions);
        missing[perturbation++ % std::uint64_t(count)] += absent;
        if (absent > 0)
          logging::log_info("{} = {:g}: {} of {} columns not in the cache", sweep.parameter, value,
                            absent, patch.directions.size());
      }
    cli::print_unusable_shards(cli::shards_missing_columns(missing, "the cache"), count);
    return;
  }
  if (shard.count > 1) {  // this process's share of the perturbed cameras, no scores
    for (const auto& sweep : sweeps)
      for (double value : *sweep.values)
        if (value != 0 && shard.owns(perturbation++)) perturbed_columns(sweep, value);
    logging::log_info(
        "shard {}/{}: {} columns simulated, {} from the column cache; run without "
        "--shard to score",
        shard.index, shard.count, counts.simulated, counts.reused);
    return;
  }

  nlohmann::json table = nlohmann::json::object();
  std::vector<io::CurvePlot> panels;
  for (const auto& sweep : sweeps) {
    analysis::ToleranceCurve curve;
    curve.parameter = sweep.parameter;
    std::vector<double> change_k, error_k;
    for (double value : *sweep.values) {
      const auto columns = value == 0 ? nominal_columns : perturbed_columns(sweep, value);
      const auto estimate = reconstruct(columns);
      const double score = recon::cw_ssim(estimate, reference, patch.width, patch.height,
                                          recon::cw_ssim_options_for(patch.width, patch.height));
      curve.values.push_back(value);
      curve.cw_ssim.push_back(score);
      change_k.push_back(recon::score_temperature(reference, estimate, kelvin).rmse_k);
      error_k.push_back(recon::score_temperature(target, estimate, kelvin).rmse_k);
      logging::log_info(
          "{} = {:g}: CW-SSIM {:.4f}; RMS {:.3f} K from the nominal camera's, {:.3f} K from the "
          "truth",
          sweep.parameter, value, score, change_k.back(), error_k.back());
    }
    curve.tolerance =
        analysis::first_crossing_below(curve.values, curve.cw_ssim, config.tolerance_level);
    logging::log_info(
        "  {} tolerance (CW-SSIM {}): {}", sweep.parameter, config.tolerance_level,
        curve.tolerance > 0 ? fmt::format("{:.3g}", curve.tolerance) : std::string("not reached"));
    table[sweep.parameter] = {{"values", curve.values},
                              {"cw_ssim", curve.cw_ssim},
                              {"tolerance", curve.tolerance},
                              {"rms_change_k", change_k},
                              {"rms_error_k", error_k}};
    panels.push_back(tolerance_panel(curve, config.tolerance_level));
  }
  logging::log_info("{} columns simulated, {} from the column cache; target {}x{} cells",
                    counts.simulated, counts.reused, patch.width, patch.height);
  io::write_text_atomically(context.side_output("misalignment.json"), table.dump(1));
  io::write_curve_plots(context.side_output("misalignment.png").string(), panels, 3, 1500, 500);
  table["target_cells"] = {patch.width, patch.height};
  schemas::write_misalignment_artifact(context.output_path(context.stage().artifact).string(),
                                       table, context.provenance());
}

}  // namespace lwir::stages
