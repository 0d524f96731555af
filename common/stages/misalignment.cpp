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

// One assembly parameter swept over its values.
struct Sweep {
  std::string parameter;
  const std::vector<double>* values;
  double optics::Assembly::*key;
};

std::vector<Sweep> sweeps_of(const analysis::MisalignmentConfig& config) {
  return {{"offset_um", &config.offsets_um, &optics::Assembly::offset_x_um},
          {"gap_change_um", &config.gap_changes_um, &optics::Assembly::gap_change_um},
          {"roll_deg", &config.rolls_deg, &optics::Assembly::roll_deg}};
}

// The study's nominal camera and what every perturbed camera is compared through: the lace on a
// centred patch of directions (the whole grid by default, dark around it: each perturbed camera
// needs only that patch's columns, docs/studies.md), one noise draw of the nominal camera (the
// same through every perturbed one), the nominal U*, and the nominal reconstruction.
class MisalignmentStudy {
 public:
  explicit MisalignmentStudy(cli::StageContext& context);
  // `--check-shards N`: the shards whose perturbed cameras the cache does not fully hold.
  void check_shards(const std::string& check);
  // `--shard I/N`: this process's share of the perturbed cameras' columns, no scores.
  void fill_shard(const cli::Shard& shard);
  // Every sweep scored (CW-SSIM against the nominal reconstruction, RMS in kelvin), the files.
  void score_and_write();

 private:
  // y = F_P x_P + noise for the patch's columns [|P|][n], reconstructed by U*, on the patch.
  std::vector<double> reconstruct(const std::vector<float>& columns) const;
  // The perturbed camera's patch columns, through the run's column cache (keyed by the camera,
  // its perturbation, the mask data, the code version and the FFT plans), so a rerun or a
  // changed tolerance level simulates nothing.
  std::vector<float> perturbed_columns(const Sweep& sweep, double value);
  nlohmann::json score_sweep(const Sweep& sweep, std::vector<io::CurvePlot>& panels);

  cli::StageContext& context_;
  const analysis::MisalignmentConfig config_;
  const recon::NoiseConfig noise_;
  const io::InputArtifact mask_;
  const optics::CameraDescription nominal_camera_;
  const int w_, h_;
  const std::size_t n_;
  const optics::MaskRaster raster_;
  std::vector<float> nominal_f_;
  std::optional<recon::Reconstructor> ustar_;
  double sigma_ = 0;
  analysis::TargetPatch patch_;
  std::vector<double> target_;
  std::vector<float> noise_draw_;
  std::vector<float> nominal_columns_;
  std::vector<double> reference_;
  std::optional<recon::TemperatureMap> kelvin_;
  std::uint64_t perturbation_ = 0;
  optics::ColumnCounts counts_;
};

MisalignmentStudy::MisalignmentStudy(cli::StageContext& context)
    : context_(context),
      config_(context.parse("misalignment", analysis::parse_misalignment_config)),
      noise_(context.parse("noise", recon::parse_noise_config)),
      mask_(context.open_input("fzp-mask")),
      nominal_camera_(optics::describe_camera(context.config(), mask_, "misalignment")),
      w_(nominal_camera_.cells_x),
      h_(nominal_camera_.cells_y),
      n_(std::size_t(w_) * std::size_t(h_)),
      raster_(optics::read_mask_raster(mask_)) {
  const auto f_input = context.open_input("kirchhoff-sim");
  nominal_f_ = optics::read_imaging_matrix(f_input).f;
  ustar_ = recon::Reconstructor::ustar(recon::read_ustar_model(context.open_input("bfgs-fit")), 1);
  sigma_ = recon::noise_sigma(recon::noise_for_imaging_matrix(noise_, f_input), nominal_f_, n_);
  patch_ = analysis::centred_patch(config_, w_, h_, context.config().file_path());
  target_ = recon::lace_target(patch_.width, patch_.height);
  const recon::SimulatedCamera nominal(nominal_f_, w_, h_, sigma_, noise_.seed);
  noise_draw_.assign(n_, 0.0f);
  nominal.add_noise(noise_draw_.data(), noise_.seed + 71);
  nominal_columns_ = optics::columns_of(nominal_f_, n_, patch_.directions);
  reference_ = reconstruct(nominal_columns_);
  // In kelvin: the lace as a temperature map on the scene's mapping (noise.scene), each
  // perturbed camera's reconstruction scored against the nominal one's and against the truth.
  kelvin_.emplace(noise_.scene, nominal_camera_.spectrum);
}

std::vector<double> MisalignmentStudy::reconstruct(const std::vector<float>& columns) const {
  const auto n = n_;
  std::vector<double> clean(n, 0.0);
  for (std::size_t k = 0; k < patch_.directions.size(); ++k)
    for (std::size_t p = 0; p < n; ++p) clean[p] += double(columns[k * n + p]) * target_[k];
  std::vector<float> sensor(n), scene(n);
  for (std::size_t p = 0; p < n; ++p) sensor[p] = float(clean[p]) + noise_draw_[p];
  ustar_->apply(sensor.data(), scene.data(), 1);
  std::vector<double> cropped;
  for (auto direction : patch_.directions) cropped.push_back(scene[direction]);
  return cropped;
}

std::vector<float> MisalignmentStudy::perturbed_columns(const Sweep& sweep, double value) {
  auto camera = nominal_camera_;
  camera.simulation.assembly.*sweep.key = value;
  optics::CameraSimulation simulation(camera, raster_, context_.artifact_dir());
  const auto simulated_before = counts_.simulated;
  auto set = simulation.cached_columns(patch_.directions, &counts_);
  logging::log_info("{} = {:g}: {} columns simulated", sweep.parameter, value,
                    counts_.simulated - simulated_before);
  return std::move(set.columns);
}

void MisalignmentStudy::check_shards(const std::string& check) {
  const int count = cli::parse_shard_count("check-shards", check);
  std::vector<std::size_t> missing(std::size_t(count), 0);
  for (const auto& sweep : sweeps_of(config_))
    for (double value : *sweep.values) {
      if (value == 0) continue;
      auto camera = nominal_camera_;
      camera.simulation.assembly.*sweep.key = value;
      optics::CameraSimulation simulation(camera, raster_, context_.artifact_dir());
      const std::size_t absent =
          patch_.directions.size() - simulation.cached_count(patch_.directions);
      missing[perturbation_++ % std::uint64_t(count)] += absent;
      if (absent > 0)
        logging::log_info("{} = {:g}: {} of {} columns not in the cache", sweep.parameter, value,
                          absent, patch_.directions.size());
    }
  cli::print_unusable_shards(cli::shards_missing_columns(missing, "the cache"), count);
}

void MisalignmentStudy::fill_shard(const cli::Shard& shard) {
  for (const auto& sweep : sweeps_of(config_))
    for (double value : *sweep.values)
      if (value != 0 && shard.owns(perturbation_++)) perturbed_columns(sweep, value);
  logging::log_info(
      "shard {}/{}: {} columns simulated, {} from the column cache; run without "
      "--shard to score",
      shard.index, shard.count, counts_.simulated, counts_.reused);
}

nlohmann::json MisalignmentStudy::score_sweep(const Sweep& sweep,
                                              std::vector<io::CurvePlot>& panels) {
  analysis::ToleranceCurve curve;
  curve.parameter = sweep.parameter;
  std::vector<double> change_k, error_k;
  for (double value : *sweep.values) {
    const auto columns = value == 0 ? nominal_columns_ : perturbed_columns(sweep, value);
    const auto estimate = reconstruct(columns);
    const double score = recon::cw_ssim(estimate, reference_, patch_.width, patch_.height,
                                        recon::cw_ssim_options_for(patch_.width, patch_.height));
    curve.values.push_back(value);
    curve.cw_ssim.push_back(score);
    change_k.push_back(recon::score_temperature(reference_, estimate, *kelvin_).rmse_k);
    error_k.push_back(recon::score_temperature(target_, estimate, *kelvin_).rmse_k);
    logging::log_info(
        "{} = {:g}: CW-SSIM {:.4f}; RMS {:.3f} K from the nominal camera's, {:.3f} K from the "
        "truth",
        sweep.parameter, value, score, change_k.back(), error_k.back());
  }
  curve.tolerance =
      analysis::first_crossing_below(curve.values, curve.cw_ssim, config_.tolerance_level);
  logging::log_info(
      "  {} tolerance (CW-SSIM {}): {}", sweep.parameter, config_.tolerance_level,
      curve.tolerance > 0 ? fmt::format("{:.3g}", curve.tolerance) : std::string("not reached"));
  panels.push_back(tolerance_panel(curve, config_.tolerance_level));
  return {{"values", curve.values},
          {"cw_ssim", curve.cw_ssim},
          {"tolerance", curve.tolerance},
          {"rms_change_k", change_k},
          {"rms_error_k", error_k}};
}

void MisalignmentStudy::score_and_write() {
  nlohmann::json table = nlohmann::json::object();
  std::vector<io::CurvePlot> panels;
  for (const auto& sweep : sweeps_of(config_)) table[sweep.parameter] = score_sweep(sweep, panels);
  logging::log_info("{} columns simulated, {} from the column cache; target {}x{} cells",
                    counts_.simulated, counts_.reused, patch_.width, patch_.height);
  io::write_text_atomically(context_.side_output("misalignment.json"), table.dump(1));
  io::write_curve_plots(context_.side_output("misalignment.png").string(), panels, 3, 1500, 500);
  table["target_cells"] = {patch_.width, patch_.height};
  schemas::write_misalignment_artifact(context_.output_path(context_.stage().artifact).string(),
                                       table, context_.provenance());
}

}  // namespace

void run_misalignment(cli::StageContext& context) {
  MisalignmentStudy study(context);
  // `--shard I/N` spreads the perturbations over processes or machines that share the artifact
  // directory.
  const cli::Shard shard = cli::parse_shard(context.option("shard"));
  if (const std::string check = context.option("check-shards"); !check.empty())
    return study.check_shards(check);
  if (shard.count > 1) return study.fill_shard(shard);
  study.score_and_write();
}

}  // namespace lwir::stages
