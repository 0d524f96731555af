// Stage `misalignment` (not in the default DAG: `make -f Makefile.pipeline study-misalignment`):
// CW-SSIM of reconstructions by the nominal U* of a camera assembled with a lateral mask shift, a
// gap change or a roll, against the nominal camera's, and the tolerance where it falls below 0.9
// (paper Fig. 10; docs/studies.md). Every perturbed F comes from the kirchhoff-sim simulator.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <random>

#include "common/analysis/cw_ssim.h"
#include "common/analysis/misalignment_study.h"
#include "common/cli/log.h"
#include "common/cli/shard.h"
#include "common/cli/stage_main.h"
#include "common/core/code_version.h"
#include "common/core/sha256.h"
#include "common/io/atomic_file.h"
#include "common/io/curve_plot.h"
#include "common/optics/mask_artifact.h"
#include "common/recon/reconstructor.h"
#include "common/recon/tikhonov.h"
#include "common/recon/ustar_artifact.h"

namespace {

using namespace lwir;

void run_misalignment(cli::StageContext& context) {
  const auto config = context.parse("misalignment", analysis::parse_misalignment_config);
  const auto geometry = context.parse("geometry", optics::parse_geometry_config);
  const auto spectrum = context.parse("spectrum", optics::parse_spectrum_config);
  const auto simulation = context.parse("simulation", optics::parse_simulation_config);
  const auto noise = context.parse("noise", recon::parse_noise_config);
  const auto mask = context.open_input("fzp-mask");
  const int w = int(mask.file().int_attribute("/", "cells_x"));
  const int h = int(mask.file().int_attribute("/", "cells_y"));
  const std::size_t n = std::size_t(w) * h;
  const auto raster = optics::read_mask_raster(mask);
  const auto nominal_f = context.open_input("kirchhoff-sim").read<float>("/F", {n, n}).data;
  const auto ustar =
      recon::Reconstructor::ustar(recon::read_ustar_model(context.open_input("bfgs-fit")), 1);
  const double sigma = recon::noise_sigma(noise, nominal_f, n);
  const auto target = analysis::lace_target(w, h);
  std::vector<float> noise_draw(n);
  {
    std::mt19937_64 random(noise.seed + 71);
    std::normal_distribution<double> normal(0.0, sigma);
    for (auto& value : noise_draw) value = float(normal(random));
  }
  // The same scene and the same noise draw through every camera.
  const auto reconstruct = [&](const std::vector<float>& f) {
    const auto clean = recon::dense_product(f, n, target);
    std::vector<float> sensor(n), scene(n);
    for (std::size_t p = 0; p < n; ++p) sensor[p] = float(clean[p]) + noise_draw[p];
    ustar.apply(sensor.data(), scene.data(), 1);
    return std::vector<double>(scene.begin(), scene.end());
  };
  const auto reference = reconstruct(nominal_f);

  struct Sweep {
    std::string parameter;
    const std::vector<double>* values;
    double optics::SimulationConfig::*key;
  };
  const Sweep sweeps[] = {
      {"offset_um", &config.offsets_um, &optics::SimulationConfig::mask_offset_x_um},
      {"gap_change_um", &config.gap_changes_um, &optics::SimulationConfig::gap_change_um},
      {"roll_deg", &config.rolls_deg, &optics::SimulationConfig::mask_roll_deg}};
  // Each perturbed F is cached under misalignment_cache/, keyed by the camera's config slice,
  // the mask's data, the perturbation and the code version: at paper scale one costs a full F
  // (about 1.5 h on 2 cores), so a rerun or a changed tolerance level reuses them, and
  // `--shard I/N` spreads them over processes or machines that share the artifact directory.
  const std::string camera_key =
      context.config().canonical_slice({"geometry", "spectrum", "simulation"}) +
      mask.record().data_sha256 + code_version();
  const cli::Shard shard = cli::parse_shard(context.option("shard"));
  std::uint64_t perturbation = 0;
  int simulated = 0, reused_count = 0;
  const auto imaging_matrix = [&](const Sweep& sweep, double value) {
    auto perturbed = simulation;
    perturbed.*sweep.key = value;
    const auto path = context.output_path("misalignment_cache") /
                      fmt::format("F_{}_{}.h5", sweep.parameter, value);  // shortest exact
    bool reused = false;
    auto f = analysis::cached_imaging_matrix(
        path, sha256_hex(camera_key + fmt::format("{} {}", sweep.parameter, value)), n,
        [&] {
          cli::log_info("{} = {:g}: simulating F", sweep.parameter, value);
          return analysis::assembled_imaging_matrix(geometry, w, h, spectrum, perturbed, raster);
        },
        reused);
    (reused ? reused_count : simulated) += 1;
    return f;
  };
  if (shard.count > 1) {  // this process's share of the perturbed F's, no scores
    for (const auto& sweep : sweeps)
      for (double value : *sweep.values)
        if (value != 0 && shard.owns(perturbation++)) imaging_matrix(sweep, value);
    cli::log_info("shard {}/{}: {} F simulated, {} already cached; run without --shard to score",
                  shard.index, shard.count, simulated, reused_count);
    return;
  }

  nlohmann::json table = nlohmann::json::object();
  std::vector<io::CurvePlot> panels;
  for (const auto& sweep : sweeps) {
    analysis::ToleranceCurve curve;
    curve.parameter = sweep.parameter;
    for (double value : *sweep.values) {
      const auto f = value == 0 ? nominal_f : imaging_matrix(sweep, value);
      const double score = analysis::cw_ssim(reconstruct(f), reference, w, h,
                                             {3, 4, std::min(7, std::min(w, h) / 3), 1e-6});
      curve.values.push_back(value);
      curve.cw_ssim.push_back(score);
      cli::log_info("{} = {:g}: CW-SSIM {:.4f}", sweep.parameter, value, score);
    }
    curve.tolerance =
        analysis::first_crossing_below(curve.values, curve.cw_ssim, config.tolerance_level);
    cli::log_info(
        "  {} tolerance (CW-SSIM {}): {}", sweep.parameter, config.tolerance_level,
        curve.tolerance > 0 ? fmt::format("{:.3g}", curve.tolerance) : std::string("not reached"));
    table[sweep.parameter] = {
        {"values", curve.values}, {"cw_ssim", curve.cw_ssim}, {"tolerance", curve.tolerance}};
    io::CurvePlot panel;
    panel.title = "CW-SSIM against " + sweep.parameter;
    panel.x_label = sweep.parameter;
    panel.y_label = "CW-SSIM";
    panel.x_min = curve.values.front();
    panel.x_max =
        curve.values.back() > curve.values.front() ? curve.values.back() : curve.values.front() + 1;
    panel.y_min = 0;
    panel.y_max = 1.05;
    panel.curves = {{"nominal U*", curve.values, curve.cw_ssim, false},
                    {fmt::format("{}", config.tolerance_level),
                     {panel.x_min, panel.x_max},
                     {config.tolerance_level, config.tolerance_level},
                     true}};
    panels.push_back(panel);
  }
  cli::log_info("{} perturbed F simulated, {} reused from misalignment_cache/", simulated,
                reused_count);
  io::write_text_atomically(context.output_path("misalignment.json"), table.dump(1));
  io::write_curve_plots(context.output_path("misalignment.png").string(), panels, 3, 1500, 500);
  io::ArtifactWriter writer(context.output_path(context.stage().artifact).string(),
                            context.provenance());
  writer.file().set_attribute("/", "table", table.dump());
  writer.commit();
}

}  // namespace

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "misalignment", run_misalignment);
}
