// Long on purpose (about 470 lines): one design's study as the steps of DesignRun (plan, whole F
// or cache, shards, optics, noise, the full-F check, the MTF per patch), which share its state.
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
// One MTF patch of the study: the mtf stage's patch (patch_rows rows, patch_half_width cells
// each side of the edge) around an edge at one angle and azimuth, and its directions.
struct Patch {
  analysis::GridPoint point;
  bool fits = false;
  int x0 = 0, y0 = 0, width = 0;
  std::vector<std::uint64_t> directions;
};

// Every direction the study of one design needs: the optics points, the MTF patches, the
// directions sampled for the full-scale estimate, and their union.
struct StudyDirections {
  std::vector<analysis::GridPoint> optics_points;
  std::vector<Patch> patches;
  std::vector<std::uint64_t> sampled;
  std::set<std::uint64_t> needed;
};

StudyDirections plan_directions(const analysis::DesignStudyConfig& study,
                                const analysis::MtfStudyConfig& mtf, int w, int h, double step_x,
                                double step_y) {
  StudyDirections plan;
  for (const auto& direction : study.directions)
    for (double angle : study.angles_deg)
      plan.optics_points.push_back(analysis::grid_point(angle, direction, w, h, step_x, step_y));
  plan.sampled = analysis::strided_directions(w, h, study.full_scale_stride);
  for (const auto& direction : study.directions)
    for (double angle : study.mtf_angles_deg) {
      Patch patch;
      patch.point = analysis::grid_point(angle, direction, w, h, step_x, step_y);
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
      plan.patches.push_back(patch);
    }
  plan.needed.insert(plan.sampled.begin(), plan.sampled.end());
  for (const auto& point : plan.optics_points)
    if (point.inside) plan.needed.insert(point.nearest);
  for (const auto& patch : plan.patches)
    plan.needed.insert(patch.directions.begin(), patch.directions.end());
  return plan;
}

// The study of one run's design, step by step (study_design lists the steps): the run's camera
// opened in the constructor, then its columns, optics, noise and MTF into the outcome.
class DesignRun {
 public:
  DesignRun(cli::StageContext& context, const analysis::DesignStudyConfig& study,
            const analysis::MtfStudyConfig& mtf, const std::string& run_config);

  StudyDirections plan() const;
  // The run's whole F when it is up to date and the study does not compare against it.
  std::optional<io::InputArtifact> whole_f();
  // `--shard` / `--check-shards`: this shard's columns into the run's cache, or the count missing.
  void share_out(const StudyDirections& plan, ColumnShards& shards);
  void read_columns(const StudyDirections& plan, const std::optional<io::InputArtifact>& whole_f);
  void score_optics(const StudyDirections& plan);
  void estimate_noise(const StudyDirections& plan);
  // compare_full_f: the cache's columns checked against F.h5 bit for bit, the exact full-scale
  // signal, and the run's F* and U* for the practical MTF beside the oracle's.
  void compare_with_full_f();
  void measure_mtf(const StudyDirections& plan);
  // The outcome, its time and columns logged (finish) or not (a shard's).
  DesignOutcome finish();
  DesignOutcome take() { return std::move(outcome_); }

 private:
  std::vector<float> column_of(std::uint64_t direction) const;
  MtfRow measure_patch(const Patch& patch, std::size_t index,
                       const std::vector<double>& mu_relative) const;

  cli::StageContext& context_;
  const analysis::DesignStudyConfig& study_;
  const analysis::MtfStudyConfig& mtf_;
  const std::string run_config_;
  const Clock::time_point start_ = Clock::now();
  DesignOutcome outcome_;
  std::filesystem::path run_dir_;
  config::RunConfig run_;
  recon::TikhonovConfig tikhonov_;
  io::InputArtifact mask_;
  optics::CameraDescription description_;
  recon::NoiseConfig noise_;
  optics::CameraSimulation camera_;
  int w_ = 0, h_ = 0;
  std::size_t n_ = 0;
  optics::MaskFoci foci_;
  double gap_um_ = 0;
  optics::ColumnSet set_;
  std::map<std::uint64_t, std::size_t> position_;
  std::optional<recon::Reconstructor> fstar_, ustar_;
};

std::string run_name(const std::string& run_config) {
  return std::filesystem::path(run_config).stem().string();
}

recon::TikhonovConfig tikhonov_of(config::RunConfig& run) {
  auto node = run.section("tikhonov", "design-study");
  return recon::parse_tikhonov_config(node);
}

recon::NoiseConfig noise_of(config::RunConfig& run, const optics::CameraDescription& description) {
  auto node = run.section("noise", "design-study");
  return recon::parse_noise_config(node).resolved_for(
      optics::camera_radiometry(description.geometry, description.spectrum));
}

DesignRun::DesignRun(cli::StageContext& context, const analysis::DesignStudyConfig& study,
                     const analysis::MtfStudyConfig& mtf, const std::string& run_config)
    : context_(context),
      study_(study),
      mtf_(mtf),
      run_config_(run_config),
      run_dir_(std::filesystem::path(study.artifacts_root) / run_name(run_config)),
      run_(pipeline::load_config(run_config)),
      tikhonov_(tikhonov_of(run_)),
      mask_(context.open_run_input(run_config, run_dir_, "fzp-mask")),
      description_(optics::describe_camera(run_, mask_, "design-study")),
      noise_(noise_of(run_, description_)),
      camera_(description_, optics::read_mask_raster(mask_), run_dir_),
      foci_(optics::read_mask_foci(mask_)),
      gap_um_(optics::assembled_gap_um(description_.geometry, description_.simulation.assembly)) {
  outcome_.run = run_name(run_config);
  outcome_.design = optics::read_mask_summary(mask_).design_label();
  w_ = description_.cells_x;
  h_ = description_.cells_y;
  n_ = camera_.cells();
  outcome_.width = w_;
  outcome_.height = h_;
}

StudyDirections DesignRun::plan() const {
  const auto& geometry = camera_.geometry();
  const double step_x = geometry.direction_tangent_x(1) - geometry.direction_tangent_x(0);
  const double step_y = geometry.direction_tangent_y(1) - geometry.direction_tangent_y(0);
  auto plan = plan_directions(study_, mtf_, w_, h_, step_x, step_y);
  logging::log_info("{} ({}, {}x{} cells): {} columns of {} needed", outcome_.run, outcome_.design,
                    w_, h_, plan.needed.size(), n_);
  return plan;
}

std::optional<io::InputArtifact> DesignRun::whole_f() {
  if (study_.compare_full_f) return std::nullopt;
  return up_to_date_whole_f(context_, run_config_, run_, run_dir_, mask_);
}

void DesignRun::share_out(const StudyDirections& plan, ColumnShards& shards) {
  std::vector<std::vector<std::uint64_t>> by_shard(std::size_t(shards.shard.count));
  for (auto direction : plan.needed)
    by_shard[shards.next++ % std::uint64_t(shards.shard.count)].push_back(direction);
  if (shards.check_only) {
    for (std::size_t index = 0; index < by_shard.size(); ++index)
      shards.missing[index] += by_shard[index].size() - camera_.cached_count(by_shard[index]);
  } else {
    camera_.cached_columns(by_shard[std::size_t(shards.shard.index)], &shards.counts);
  }
}

void DesignRun::read_columns(const StudyDirections& plan,
                             const std::optional<io::InputArtifact>& whole_f) {
  const std::vector<std::uint64_t> wanted(plan.needed.begin(), plan.needed.end());
  outcome_.columns_from = whole_f ? "F.h5" : "column cache";
  if (whole_f) outcome_.counts.reused = wanted.size();
  set_ = whole_f ? whole_f_columns(*whole_f, wanted)
                 : camera_.cached_columns(wanted, &outcome_.counts);
  for (std::size_t k = 0; k < set_.directions.size(); ++k) position_[set_.directions[k]] = k;
}

std::vector<float> DesignRun::column_of(std::uint64_t direction) const {
  const float* begin = set_.columns.data() + position_.at(direction) * n_;
  return std::vector<float>(begin, begin + n_);
}

void DesignRun::score_optics(const StudyDirections& plan) {
  const auto& geometry = camera_.geometry();
  for (const auto& point : plan.optics_points) {
    OpticsRow row{point, {}};
    if (point.inside) {
      const auto tangents = optics::direction_tangents(geometry, point.nearest);
      const auto spots = analysis::predicted_spot_cells(foci_.focus_um, foci_.axis, gap_um_,
                                                        geometry.cell_pitch_um(), w_, h_,
                                                        tangents[0], tangents[1]);
      row.optics = analysis::column_optics(column_of(point.nearest), w_, h_, spots);
    }
    outcome_.optics.push_back(row);
  }
}

void DesignRun::estimate_noise(const StudyDirections& plan) {
  std::vector<float> sampled_columns;
  for (auto direction : plan.sampled) {
    const auto column = column_of(direction);
    sampled_columns.insert(sampled_columns.end(), column.begin(), column.end());
  }
  const auto n = n_, w = std::size_t(w_), h = std::size_t(h_);
  outcome_.full_scale =
      analysis::estimated_full_scale_signal(sampled_columns, n, plan.sampled.size(), n);
  outcome_.sigma =
      study_.absolute_sigma > 0 ? study_.absolute_sigma : noise_.sigma_for(outcome_.full_scale);
  const std::size_t centre_cell = (h / 2) * w + w / 2;
  outcome_.raw_noise_centre =
      outcome_.sigma /
      analysis::estimated_cell_response(sampled_columns, n, plan.sampled.size(), n, centre_cell);
  outcome_.kelvin_per_unit = noise_.scene.kelvin_per_unit(description_.spectrum, 0.0);
  logging::log_info(
      "{}: raw frame noise at the centre {:.4g} scene units = {:.1f} mK (sigma {:.4g})",
      outcome_.run, outcome_.raw_noise_centre,
      1e3 * outcome_.raw_noise_centre * outcome_.kelvin_per_unit, outcome_.sigma);
}

void DesignRun::compare_with_full_f() {
  const auto n = n_;
  const auto full =
      optics::read_imaging_matrix(context_.open_run_input(run_config_, run_dir_, "kirchhoff-sim"));
  outcome_.full_scale_exact = recon::full_scale_signal(full.f, n);
  for (std::size_t k = 0; k < set_.directions.size(); ++k)
    for (std::size_t p = 0; p < n; ++p)
      if (set_.columns[k * n + p] != full.f[p * n + set_.directions[k]])
        throw RuntimeError(fmt::format("{}: column {} differs from {}/F.h5", outcome_.run,
                                       set_.directions[k], run_dir_.string()));
  logging::log_info(
      "{}: full-scale signal {:.5g} exact, {:.5g} estimated (ratio {:.3f}); {} "
      "columns equal to F.h5's",
      outcome_.run, outcome_.full_scale_exact, outcome_.full_scale,
      outcome_.full_scale / outcome_.full_scale_exact, set_.directions.size());
  auto fstar_input = context_.open_run_input(run_config_, run_dir_, "tikhonov");
  fstar_ = recon::Reconstructor::dense(recon::read_fstar_artifact(fstar_input).fstar, n, 1);
  ustar_ = recon::Reconstructor::ustar(
      recon::read_ustar_model(context_.open_run_input(run_config_, run_dir_, "bfgs-fit")), 1);
}

void DesignRun::measure_mtf(const StudyDirections& plan) {
  std::vector<double> mu_relative;
  for (int i = 0; i < tikhonov_.mu_points; ++i)
    mu_relative.push_back(tikhonov_.mu_relative_min *
                          std::pow(tikhonov_.mu_relative_max / tikhonov_.mu_relative_min,
                                   double(i) / std::max(1, tikhonov_.mu_points - 1)));
  for (std::size_t index = 0; index < plan.patches.size(); ++index)
    outcome_.mtf.push_back(measure_patch(plan.patches[index], index, mu_relative));
}

// The oracle-support Tikhonov decoder of the patch's columns, mu by the tikhonov rule; the
// slanted square through it with mtf.repeats noise draws (and through F* and U* with
// compare_full_f).
MtfRow DesignRun::measure_patch(const Patch& patch, std::size_t index,
                                const std::vector<double>& mu_relative) const {
  const auto n = n_;
  const int w = w_, h = h_;
  MtfRow row;
  row.point = patch.point;
  row.patch_width = patch.width;
  row.patch_rows = mtf_.patch_rows;
  if (!patch.fits) {
    row.reason = fmt::format("edge at cell ({:.1f}, {:.1f}) of {}x{}: the patch does not fit",
                             patch.point.centre_x, patch.point.centre_y, w, h);
    return row;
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
       recon::make_scenes(patch.width, mtf_.patch_rows, tikhonov_.test_scenes, noise_.seed))
    scenes.push_back(scene.values);
  decoder.choose_mu(scenes, outcome_.sigma, noise_.seed + 1000 + index, mu_relative);
  row.mu_relative = decoder.mu() / std::pow(decoder.largest_singular_value(), 2);
  // The target, dark outside the patch.
  const auto full_scene =
      analysis::slanted_square_scene(w, h, patch.point.centre_x, patch.point.centre_y, mtf_);
  std::vector<double> scene(size);
  for (std::size_t k = 0; k < size; ++k) scene[k] = full_scene[patch.directions[k]];
  const auto clean = decoder.forward(scene);
  std::vector<analysis::MtfCurve> oracle_curves, fstar_curves, ustar_curves;
  try {
    for (int r = 0; r < mtf_.repeats; ++r) {
      std::mt19937_64 random(noise_.seed + 7'919ull * (index + 1) + std::uint64_t(r));
      std::normal_distribution<double> normal(0.0, outcome_.sigma);
      std::vector<double> y(clean);
      for (auto& value : y) value += normal(random);
      const auto estimate = decoder.reconstruct(y);
      oracle_curves.push_back(analysis::slanted_edge_mtf(estimate, patch.width, mtf_.patch_rows));
      if (fstar_) {
        std::vector<float> sensor(y.begin(), y.end()), full(n);
        const std::pair<const recon::Reconstructor*, std::vector<analysis::MtfCurve>*> decoders[] =
            {{&*fstar_, &fstar_curves}, {&*ustar_, &ustar_curves}};
        for (const auto& [reconstructor, curves] : decoders) {
          reconstructor->apply(sensor.data(), full.data(), 1);
          curves->push_back(analysis::slanted_edge_mtf(
              crop(full, w, patch.x0, patch.y0, patch.width, mtf_.patch_rows), patch.width,
              mtf_.patch_rows));
        }
      }
    }
  } catch (const analysis::NoEdgeFound& error) {
    row.status = "no edge";
    row.reason = error.what();
    return row;
  }
  row.status = "measured";
  row.noise_std = decoder.noise_std(std::size_t(mtf_.patch_rows / 2) * std::size_t(patch.width) +
                                        std::size_t(std::lround(patch.point.centre_x) - patch.x0),
                                    outcome_.sigma);
  summarise(oracle_curves, row.curve, row.mtf50_std);
  if (fstar_) {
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
      1e3 * row.noise_std * outcome_.kelvin_per_unit,
      fstar_ ? fmt::format("; full F*: {:.3f}, U*: {:.3f}", row.fstar_mtf50, row.ustar_mtf50)
             : std::string());
  return row;
}

DesignOutcome DesignRun::finish() {
  outcome_.seconds = std::chrono::duration<double>(Clock::now() - start_).count();
  logging::log_info("{}: {:.0f} s, {} columns simulated, {} from the {}; sigma {:.4g}",
                    outcome_.run, outcome_.seconds, outcome_.counts.simulated,
                    outcome_.counts.reused, outcome_.columns_from, outcome_.sigma);
  return take();
}

}  // namespace

DesignOutcome study_design(cli::StageContext& context, const analysis::DesignStudyConfig& study,
                           const analysis::MtfStudyConfig& mtf, const std::string& run_config,
                           ColumnShards* shards) {
  DesignRun design(context, study, mtf, run_config);
  const auto plan = design.plan();
  const auto whole_f = design.whole_f();
  if (shards) {
    if (!whole_f) design.share_out(plan, *shards);  // nothing to simulate with a whole F
    return design.take();
  }
  design.read_columns(plan, whole_f);
  design.score_optics(plan);
  design.estimate_noise(plan);
  if (study.compare_full_f) design.compare_with_full_f();
  design.measure_mtf(plan);
  return design.finish();
}

}  // namespace lwir::stages
