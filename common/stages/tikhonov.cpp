#include "common/stages/tikhonov.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/core/errors.h"
#include "common/io/curve_plot.h"
#include "common/logging/log.h"
#include "common/optics/imaging_matrix.h"
#include "common/recon/fstar_artifact.h"
#include "common/recon/scenes.h"

namespace lwir::stages {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The sweep against mu: both criteria normalised to their minimum, the chosen mu marked.
io::CurvePlot sweep_plot(const recon::FstarArtifact& result) {
  const auto& sweep = result.sweep;
  io::CurvePlot plot;
  plot.title = "Tikhonov regularisation: choice of mu";
  plot.x_label = "regularisation mu (units of F^2)";
  plot.y_label = "criterion / its minimum";
  plot.log_x = plot.log_y = true;
  const auto normalised = [](std::vector<double> values) {
    const double low = *std::min_element(values.begin(), values.end());
    for (double& value : values) value = low > 0 ? value / low : value;
    return values;
  };
  const auto error = normalised(sweep.error), gcv = normalised(sweep.gcv);
  plot.x_min = sweep.mu.front();
  plot.x_max = sweep.mu.back();
  plot.y_min = 0.9;
  plot.y_max = 1.1 * std::max(*std::max_element(error.begin(), error.end()),
                              *std::max_element(gcv.begin(), gcv.end()));
  plot.curves.push_back({"mean relative squared error (simulated scenes)", sweep.mu, error});
  plot.curves.push_back({"GCV", sweep.mu, gcv});
  plot.curves.push_back({fmt::format("chosen mu = {:.3g} ({})", result.mu, result.mu_choice),
                         {result.mu, result.mu},
                         {plot.y_min, plot.y_max},
                         /*dashed=*/true});
  return plot;
}

}  // namespace

void run_tikhonov(cli::StageContext& context) {
  const auto config = context.parse("tikhonov", recon::parse_tikhonov_config);
  auto noise = context.parse("noise", recon::parse_noise_config);

  recon::FstarArtifact result;
  recon::DenseMatrix f;
  {
    const auto f_input = context.open_input("kirchhoff-sim");
    noise = recon::noise_for_imaging_matrix(noise, f_input);
    auto imaging = optics::read_imaging_matrix(f_input);
    result.cells_x = imaging.width;
    result.cells_y = imaging.height;
    const std::uint64_t n = result.size();
    f = recon::DenseMatrix{n, n, {imaging.f.begin(), imaging.f.end()}};
  }  // the float copy is released here: memory is tight
  const std::uint64_t n = result.size();

  result.full_scale_signal = recon::full_scale_signal(f);
  auto start = std::chrono::steady_clock::now();
  const auto svd = recon::singular_value_decomposition(std::move(f));
  const double s_max = svd.s.front(), s_min = svd.s.back();
  logging::log_info(
      "SVD of the {}x{} F in {:.1f} s: singular values {:.4g} .. {:.4g}, condition {:.4g}", n, n,
      seconds_since(start), s_max, s_min, s_max / s_min);

  result.noise_sigma = noise.sigma_for(result.full_scale_signal);
  const auto scenes =
      recon::make_scenes(result.cells_x, result.cells_y, config.test_scenes, noise.seed);
  std::vector<std::vector<double>> scene_values;
  for (const auto& scene : scenes) scene_values.push_back(scene.values);
  std::vector<double> mu_values;
  for (int i = 0; i < config.mu_points; ++i) {
    const double t = double(i) / (config.mu_points - 1);
    mu_values.push_back(s_max * s_max * config.mu_relative_min *
                        std::pow(config.mu_relative_max / config.mu_relative_min, t));
  }
  result.sweep =
      recon::sweep_mu(svd, scene_values, result.noise_sigma, noise.seed + 1000, mu_values);
  const auto& sweep = result.sweep;
  const auto best_error =
      std::min_element(sweep.error.begin(), sweep.error.end()) - sweep.error.begin();
  const auto best_gcv = std::min_element(sweep.gcv.begin(), sweep.gcv.end()) - sweep.gcv.begin();
  result.mu_choice = config.mu_choice;
  result.mu_by_error = sweep.mu[best_error];
  result.mu_by_gcv = sweep.mu[best_gcv];
  result.mu = config.mu_choice == "error" ? result.mu_by_error
              : config.mu_choice == "gcv" ? result.mu_by_gcv
                                          : config.mu * s_max * s_max;
  const double mu = result.mu;
  result.mu_relative = mu / (s_max * s_max);
  result.condition_number = s_max / s_min;
  result.regularised_condition_number =
      (s_max / (s_max * s_max + mu)) / (s_min / (s_min * s_min + mu));
  logging::log_info(
      "noise sigma {:.3g} ({}; full scale {:.4g}); mu by error {:.3g} (error {:.4g}), "
      "by GCV {:.3g}; chosen ({}) {:.3g}",
      result.noise_sigma, noise.describe(), result.full_scale_signal, result.mu_by_error,
      sweep.error[best_error], result.mu_by_gcv, config.mu_choice, mu);
  if (best_error == 0 || best_error + 1 == std::ptrdiff_t(sweep.mu.size()))
    logging::log_warning("the error minimum lies at the edge of the mu range; widen it");

  start = std::chrono::steady_clock::now();
  result.fstar = recon::tikhonov_inverse(svd, mu);
  result.singular_values = svd.s;
  logging::log_info("F* assembled in {:.1f} s", seconds_since(start));

  io::write_curve_plots(context.side_output("tikhonov_sweep.png").string(), {sweep_plot(result)});
  recon::write_fstar_artifact(context.output_path(context.stage().artifact).string(), result,
                              context.provenance());
}

}  // namespace lwir::stages
