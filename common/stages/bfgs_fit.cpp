#include "common/stages/bfgs_fit.h"

#include <algorithm>
#include <array>
#include <memory>
#include <optional>

#include "common/core/errors.h"
#include "common/io/curve_plot.h"
#include "common/logging/log.h"
#include "common/optics/imaging_matrix.h"
#include "common/recon/decoder_noise.h"
#include "common/recon/fstar_artifact.h"
#include "common/recon/image_scores_io.h"
#include "common/recon/reconstructor.h"
#include "common/recon/temperature_scores.h"
#include "common/recon/tikhonov.h"
#include "common/recon/ustar_artifact.h"
#include "common/recon/ustar_scene_objective.h"
#include "common/ura/ura_artifact.h"

namespace lwir::stages {
namespace {

io::CurvePlot convergence_plot(const std::vector<double>& evaluation,
                               const std::vector<double>& objective,
                               const std::string& description) {
  io::CurvePlot plot;
  plot.title = "U* fit: L-BFGS convergence";
  plot.x_label = "objective evaluation";
  plot.y_label = "objective J: " + description;
  plot.log_x = plot.log_y = true;
  plot.x_min = 1;
  plot.x_max = std::max(2.0, evaluation.empty() ? 2.0 : evaluation.back());
  if (!objective.empty()) {
    const auto [low, high] = std::minmax_element(objective.begin(), objective.end());
    plot.y_min = 0.8 * std::max(*low, 1e-300);
    plot.y_max = 1.25 * *high;
  }
  plot.curves.push_back({"J after each evaluation", evaluation, objective});
  return plot;
}

// What the fit reads: its config, the URA, F* and F.
struct FitInputs {
  recon::UstarConfig config;
  recon::NoiseConfig noise;
  std::string kaist_root;
  ura::CodedAperture aperture;
  recon::FstarArtifact tikhonov;
  io::InputArtifact f_input;
  optics::ImagingMatrix imaging;
  std::uint64_t size() const { return tikhonov.size(); }
};

FitInputs open_fit_inputs(cli::StageContext& context) {
  auto config = context.parse("ustar", recon::parse_ustar_config);
  auto noise = context.parse("noise", recon::parse_noise_config);
  auto kaist_root = context.parse("quality", recon::parse_quality_config).kaist_root;
  auto aperture = ura::read_ura_artifact(context.open_input("ura"));
  auto tikhonov =
      recon::read_fstar_artifact(context.open_input("tikhonov"), aperture.width, aperture.height);
  // F for the flat-field term, the training scenes, the quality report and the noise figures.
  auto f_input = context.open_input("kirchhoff-sim");
  auto imaging = optics::read_imaging_matrix(f_input);
  if (imaging.size() != tikhonov.size())
    throw RuntimeError(fmt::format("{}: F is for a {}x{} grid, F* for {}x{}", "F.h5", imaging.width,
                                   imaging.height, aperture.width, aperture.height));
  return {std::move(config),   std::move(noise),   std::move(kaist_root), std::move(aperture),
          std::move(tikhonov), std::move(f_input), std::move(imaging)};
}

// U* by L-BFGS on the Frobenius objective (with the flat-field term y = F 1, target F* y) or on
// the training scenes; its convergence plot.
recon::UstarModel fit_decoder(cli::StageContext& context, const FitInputs& in,
                              recon::UstarFitReport& report) {
  const auto& config = in.config;
  const auto& fstar = in.tikhonov.fstar;
  const auto& f = in.imaging.f;
  // Only the Frobenius objective uses it (two passes over n^2 entries).
  std::optional<recon::FlatFieldTerm> flat;
  if (config.objective == recon::UstarObjective::frobenius && config.flat_field_weight > 0)
    flat = recon::make_flat_field_term(f, fstar, in.size(), config.flat_field_weight);
  // The training scenes of the prior-weighted fit: their own scene and noise seeds, apart from
  // the quality report's (noise.seed + 7) and every other stage's draws.
  std::unique_ptr<recon::TrainingSet> training;
  std::unique_ptr<recon::UstarSceneObjective> scenes;
  if (config.objective == recon::UstarObjective::scenes) {
    const recon::SimulatedCamera camera(f, in.aperture.width, in.aperture.height,
                                        in.tikhonov.noise_sigma);
    const bool to_fstar = config.scene_target == recon::SceneTarget::fstar;
    training = std::make_unique<recon::TrainingSet>(
        recon::make_training_set(camera, to_fstar ? &fstar : nullptr,
                                 std::size_t(config.training_scenes), in.noise.seed + 100'000));
    scenes = std::make_unique<recon::UstarSceneObjective>(*training, in.aperture.width,
                                                          in.aperture.height, config.terms);
    logging::log_info("U* fitted on {} training scenes against {}", training->count,
                      to_fstar ? "F* y" : "the scenes themselves");
  }
  auto model =
      recon::fit_ustar(fstar, in.aperture, config, report, flat ? &*flat : nullptr, scenes.get());
  logging::log_info(
      "L-BFGS: {} iterations, {} evaluations, {:.1f} s; objective {:.4g} -> {:.4g}; "
      "||U* - F*|| / ||F*|| = {:.4g}{}",
      report.iterations, report.evaluations, report.seconds, report.initial_objective,
      report.objective, report.relative_error,
      report.stop_reason.empty() ? "" : " (line search stopped: " + report.stop_reason + ")");
  std::vector<double> evaluation(report.objective_history.size());
  for (std::size_t k = 0; k < evaluation.size(); ++k) evaluation[k] = double(k + 1);
  io::write_curve_plots(context.side_output("bfgs_convergence.png").string(),
                        {convergence_plot(evaluation, report.objective_history,
                                          recon::ustar_objective_description(config))});
  return model;
}

using MethodList = std::array<std::pair<const char*, const recon::MethodScore*>, 3>;

MethodList methods_of(const recon::QualityReport& quality) {
  return {
      {{"U^-1 (plain decoder)", &quality.decoder}, {"U*", &quality.ustar}, {"F*", &quality.fstar}}};
}

// Quality report: U^-1, U* and F* on scenes imaged through the simulated F with noise.
recon::QualityReport quality_of(cli::StageContext& context, const FitInputs& in,
                                const recon::UstarModel& model) {
  const auto quality =
      recon::quality_report(in.imaging.f, in.tikhonov.fstar, model, in.aperture,
                            in.tikhonov.noise_sigma, in.noise.seed + 7, in.kaist_root);
  logging::log_info(
      "quality over {} scenes (PSNR dB / SSIM against each scene's range; peak 1; CW-SSIM; ms per "
      "frame):",
      quality.scenes.size());
  for (const auto& [name, method] : methods_of(quality))
    logging::log_info("  {:<21} {:6.2f} / {:.3f};  {:6.2f} / {:.3f};  {};  {:.4f}", name,
                      method->mean.psnr_range_db, method->mean.ssim_range,
                      method->mean.psnr_peak1_db, method->mean.ssim_peak1,
                      recon::score_text(method->mean.cw_ssim), 1e3 * method->seconds_per_frame);
  logging::log_info("  U* is {:.2f} dB from F* and {:.2f} dB above U^-1 (scene range)",
                    quality.fstar.mean.psnr_range_db - quality.ustar.mean.psnr_range_db,
                    quality.ustar.mean.psnr_range_db - quality.decoder.mean.psnr_range_db);
  recon::write_contact_sheet(context.side_output("quality_contact_sheet.png").string(), quality,
                             in.aperture.width, in.aperture.height);
  return quality;
}

// The quality scenes as temperature maps (scene 0 = zero_k, 1 = one_k, linear in radiance).
void score_temperature_maps(const FitInputs& in, const recon::QualityReport& quality,
                            const optics::SpectrumConfig& spectrum,
                            recon::CameraNoiseReport& noise_report) {
  const recon::TemperatureMap temperature(in.noise.scene, spectrum);
  logging::log_info(
      "temperature maps ({:g} K to {:g} K scenes): RMS error in K; PSNR against each map's "
      "range in K",
      in.noise.scene.zero_k, in.noise.scene.one_k);
  for (const auto& [name, method] : methods_of(quality)) {
    std::vector<recon::TemperatureScore> scores;
    for (std::size_t s = 0; s < quality.scenes.size(); ++s)
      scores.push_back(recon::score_temperature(quality.scenes[s].truth, method->reconstructions[s],
                                                temperature));
    const auto mean = recon::mean_temperature_score(scores);
    const std::string key = method == &quality.decoder ? "U^-1" : name;
    logging::log_info("  {:<21} {:.3f} K; {:6.2f} dB (mean range {:.2f} K)", name, mean.rmse_k,
                      mean.psnr_range_db, mean.range_k);
    noise_report.temperature_maps[key] = {{"rmse_k", mean.rmse_k},
                                          {"psnr_range_db", mean.psnr_range_db},
                                          {"range_k", mean.range_k},
                                          {"scenes", scores.size()}};
  }
}

// The noise figures: the raw frame's NETD, the quality scenes in kelvin and each decoder's
// reconstructed noise (256 draws).
recon::CameraNoiseReport noise_figures(const FitInputs& in, const recon::UstarModel& model,
                                       const recon::QualityReport& quality,
                                       const std::vector<float>& flat_response) {
  const double noise_sigma = in.tikhonov.noise_sigma;
  const auto resolved_noise = recon::noise_for_imaging_matrix(in.noise, in.f_input);
  const auto spectrum =
      optics::read_imaging_matrix_radiometry(in.f_input, "for the kelvin scale").spectrum;
  auto noise_report = recon::camera_noise_report(resolved_noise, noise_sigma, flat_response,
                                                 in.aperture.width, in.aperture.height, spectrum);
  score_temperature_maps(in, quality, spectrum, noise_report);
  constexpr int draws = 256, batch = 16;
  const std::uint64_t stream = in.noise.seed + 500'000;
  const auto w = in.aperture.width, h = in.aperture.height;
  noise_report.decoders = {
      {"U^-1",
       recon::decoder_noise(recon::Reconstructor::decoder(in.aperture, quality.decoder_gain, batch),
                            w, h, noise_sigma, draws, stream)},
      {"U*", recon::decoder_noise(recon::Reconstructor::ustar(model, batch), w, h, noise_sigma,
                                  draws, stream)},
      {"F*", recon::decoder_noise(recon::Reconstructor::dense(in.tikhonov.fstar, in.size(), batch),
                                  w, h, noise_sigma, draws, stream)}};
  logging::log_info("noise: {}", resolved_noise.describe());
  for (const auto& line : noise_report.lines()) logging::log_info("  {}", line);
  return noise_report;
}

}  // namespace

void run_bfgs_fit(cli::StageContext& context) {
  const auto in = open_fit_inputs(context);
  recon::UstarFitReport report;
  const auto model = fit_decoder(context, in, report);
  const auto quality = quality_of(context, in, model);
  const auto flat_response = recon::flat_response(in.imaging.f, in.size());
  const auto noise_report = noise_figures(in, model, quality, flat_response);
  recon::write_ustar_artifact(context.output_path(context.stage().artifact).string(), model, report,
                              quality, in.config, flat_response, noise_report.to_json(),
                              context.provenance());
}

}  // namespace lwir::stages
