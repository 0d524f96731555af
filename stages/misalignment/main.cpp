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
#include "common/cli/stage_main.h"
#include "common/io/atomic_file.h"
#include "common/io/curve_plot.h"
#include "common/optics/mask_artifact.h"
#include "common/recon/reconstructor.h"
#include "common/recon/tikhonov.h"
#include "common/recon/ustar_artifact.h"

namespace {

using namespace lwir;

void run_misalignment(cli::StageContext& context) {
  auto node = context.section("misalignment");
  const auto config = analysis::parse_misalignment_config(node);
  auto geometry_node = context.section("geometry");
  const auto geometry = optics::parse_geometry_config(geometry_node);
  auto spectrum_node = context.section("spectrum");
  const auto spectrum = optics::parse_spectrum_config(spectrum_node);
  auto simulation_node = context.section("simulation");
  const auto simulation = optics::parse_simulation_config(simulation_node);
  auto noise_node = context.section("noise");
  const auto noise = recon::parse_noise_config(noise_node);
  const auto mask = context.open_input("fzp-mask");
  const int w = int(mask.file().int_attribute("/", "cells_x"));
  const int h = int(mask.file().int_attribute("/", "cells_y"));
  const std::size_t n = std::size_t(w) * h;
  const auto raster = optics::read_mask_raster(mask);
  const auto nominal_f = context.open_input("kirchhoff-sim").read<float>("/F", {n, n}).data;
  const auto ustar =
      recon::Reconstructor::ustar(recon::read_ustar_model(context.open_input("bfgs-fit")), 1);
  const double sigma = noise.relative_sigma * recon::full_scale_signal(nominal_f, n);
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
  nlohmann::json table = nlohmann::json::object();
  std::vector<io::CurvePlot> panels;
  for (const auto& sweep : sweeps) {
    analysis::ToleranceCurve curve;
    curve.parameter = sweep.parameter;
    for (double value : *sweep.values) {
      auto perturbed = simulation;
      perturbed.*sweep.key = value;
      const auto f = value == 0 ? nominal_f
                                : analysis::assembled_imaging_matrix(geometry, w, h, spectrum,
                                                                     perturbed, raster);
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
