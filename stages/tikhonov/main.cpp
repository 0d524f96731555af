// Stage `tikhonov`: the regularised inverse F* of F.h5 (paper eq. 2, section 4.3 step 2), with mu
// chosen by the reconstruction error on simulated noisy scenes (or GCV, or fixed).
#include <chrono>
#include <cmath>

#include "common/cli/log.h"
#include "common/cli/stage_main.h"
#include "common/core/errors.h"
#include "common/io/line_plot.h"
#include "common/recon/test_scenes.h"
#include "common/recon/tikhonov.h"

namespace {

using namespace lwir;

void run_tikhonov(cli::StageContext& context) {
  auto tikhonov_node = context.section("tikhonov");
  auto noise_node = context.section("noise");
  const auto config = recon::parse_tikhonov_config(tikhonov_node);
  const auto noise = recon::parse_noise_config(noise_node);

  const auto input = context.open_input("kirchhoff-sim");
  const auto cells_x = input.file().int_attribute("/", "cells_x");
  const auto cells_y = input.file().int_attribute("/", "cells_y");
  const std::uint64_t n = std::uint64_t(cells_x * cells_y);
  recon::DenseMatrix f{n, n, {}};
  {
    const auto f_float = input.read<float>("/F", {n, n});  // released here: memory is tight
    f.values.assign(f_float.data.begin(), f_float.data.end());
  }

  const double full_scale = recon::full_scale_signal(f);
  auto start = std::chrono::steady_clock::now();
  const auto svd = recon::singular_value_decomposition(std::move(f));
  const double svd_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double s_max = svd.s.front(), s_min = svd.s.back();
  cli::log_info(
      "SVD of the {}x{} F in {:.1f} s: singular values {:.4g} .. {:.4g}, condition {:.4g}", n, n,
      svd_s, s_max, s_min, s_max / s_min);

  const double sigma = noise.relative_sigma * full_scale;
  const auto scenes =
      recon::make_test_scenes(int(cells_x), int(cells_y), config.test_scenes, noise.seed);
  std::vector<std::vector<double>> scene_values;
  for (const auto& scene : scenes) scene_values.push_back(scene.values);
  std::vector<double> mu_values;
  for (int i = 0; i < config.mu_points; ++i) {
    const double t = double(i) / (config.mu_points - 1);
    mu_values.push_back(s_max * s_max * config.mu_relative_min *
                        std::pow(config.mu_relative_max / config.mu_relative_min, t));
  }
  const auto sweep = recon::sweep_mu(svd, scene_values, sigma, noise.seed + 1000, mu_values);
  const auto best_error =
      std::min_element(sweep.error.begin(), sweep.error.end()) - sweep.error.begin();
  const auto best_gcv = std::min_element(sweep.gcv.begin(), sweep.gcv.end()) - sweep.gcv.begin();
  double mu = config.mu_choice == "error" ? sweep.mu[best_error]
              : config.mu_choice == "gcv" ? sweep.mu[best_gcv]
                                          : config.mu * s_max * s_max;
  cli::log_info(
      "noise sigma {:.3g} ({} of full scale {:.4g}); mu by error {:.3g} (error {:.4g}), "
      "by GCV {:.3g}; chosen ({}) {:.3g}",
      sigma, noise.relative_sigma, full_scale, sweep.mu[best_error], sweep.error[best_error],
      sweep.mu[best_gcv], config.mu_choice, mu);
  if (best_error == 0 || best_error + 1 == std::ptrdiff_t(sweep.mu.size()))
    cli::log_warning("the error minimum lies at the edge of the mu range; widen it");

  start = std::chrono::steady_clock::now();
  const auto fstar = recon::tikhonov_inverse(svd, mu);
  cli::log_info("F* assembled in {:.1f} s",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());

  std::vector<double> error_normalised = sweep.error, gcv_normalised = sweep.gcv;
  io::write_log_log_plot(context.side_output("tikhonov_sweep.png").string(),
                         {{sweep.mu, error_normalised, {0.3f, 0.7f, 1.0f}},
                          {sweep.mu, gcv_normalised, {1.0f, 0.5f, 0.2f}}},
                         mu);

  io::ArtifactWriter writer(context.output_path(context.stage().artifact).string(),
                            context.provenance());
  writer.write("/Fstar", fstar, {n, n}, io::DatasetOptions{{128, 128}, 0});
  writer.write("/singular_values", svd.s, {n});
  writer.write("/mu_sweep/mu", sweep.mu, {sweep.mu.size()});
  writer.write("/mu_sweep/error", sweep.error, {sweep.mu.size()});
  writer.write("/mu_sweep/gcv", sweep.gcv, {sweep.mu.size()});
  auto& file = writer.file();
  file.set_attribute("/", "mu", mu);
  file.set_attribute("/", "mu_relative", mu / (s_max * s_max));
  file.set_attribute("/", "mu_choice", config.mu_choice);
  file.set_attribute("/", "mu_by_error", sweep.mu[best_error]);
  file.set_attribute("/", "mu_by_gcv", sweep.mu[best_gcv]);
  file.set_attribute("/", "condition_number", s_max / s_min);
  file.set_attribute("/", "regularised_condition_number",
                     (s_max / (s_max * s_max + mu)) / (s_min / (s_min * s_min + mu)));
  file.set_attribute("/", "full_scale_signal", full_scale);
  file.set_attribute("/", "noise_sigma", sigma);
  file.set_attribute("/", "cells_x", cells_x);
  file.set_attribute("/", "cells_y", cells_y);
  writer.commit();
}

}  // namespace

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "tikhonov", run_tikhonov);
}
