#include "common/pipeline/stage_registry.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "common/analysis/as_built_config.h"
#include "common/analysis/calibration_config.h"
#include "common/analysis/design_study.h"
#include "common/analysis/misalignment_study.h"
#include "common/analysis/mtf_comparison.h"
#include "common/analysis/mtf_study.h"
#include "common/bolometer/raw_simulation.h"
#include "common/core/errors.h"
#include "common/kaist/evaluation_config.h"
#include "common/kaist/sample_generator.h"
#include "common/kaist/synth_config.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/simulation_config.h"
#include "common/optics/mask_design.h"
#include "common/optics/spectrum.h"
#include "common/recon/quality_report.h"
#include "common/recon/reconstruct_config.h"
#include "common/recon/tikhonov.h"
#include "common/recon/ustar.h"
#include "common/ura/ura_config.h"

namespace lwir::pipeline {

const std::vector<StageInfo>& all_stages() {
  static const std::vector<StageInfo> stages = {
      {"ura",
       "1",
       "Singer URA / MURA pattern, its mosaic and exact decoder",
       {"ura"},
       {},
       "ura.h5",
       "ura/1"},
      {"fzp-mask",
       "1",
       "focusing sparse URA mask (off-axis zone plates) or a baseline mask, as a raster",
       {"geometry", "mask"},
       {"ura"},
       "mask.h5",
       "mask/1"},
      {"kirchhoff-sim",
       "1",
       "imaging matrix F from the Fresnel-Kirchhoff integral (angular spectrum, 8-14 um)",
       {"geometry", "spectrum", "simulation"},
       {"fzp-mask"},
       "F.h5",
       "F/1",
       {{"shard", "I/N: compute directions d with d mod N = I into F.shard-I-of-N.h5"},
        {"merge", "N: assemble F.h5 from the N shards (refused, naming them, if any is unusable)"},
        {"check-shards",
         "N: print the indices of the shards of N that --merge could not use (missing, damaged, "
         "foreign), one line; why on stderr"},
        {"directions",
         "IX0:IX1,IY0:IY1 (half-open) or @FILE (one index a line): only these columns, through "
         "the run's column cache, into --output (schema F-columns/1)"},
        {"output", "FILE: where --directions writes its columns"}}},
      {"tikhonov",
       "1",
       "Tikhonov-regularised inverse F* with mu chosen on simulated noisy scenes or by GCV",
       {"tikhonov", "noise"},
       {"kirchhoff-sim"},
       "Fstar.h5",
       "Fstar/1"},
      {"bfgs-fit",
       "1",
       "U* = alpha U^-1 beta + u v^T fitted to F* by L-BFGS (one FFT pair per frame)",
       {"ustar", "noise", "quality"},
       {"tikhonov", "ura", "kirchhoff-sim"},
       "ustar.h5",
       "ustar/3"},
      {"sensor-sim",
       "1",
       "simulated sensor images y = F x + noise of test scenes, and raw bolometer frames with a "
       "fixed-pattern gain/offset and their flat fields",
       {"sensor_sim", "flat_field", "noise", "geometry"},
       {"kirchhoff-sim"},
       "sensor.h5",
       "sensor/1"},
      {"reconstruct",
       "1",
       "sensor images (binned, or raw through a two-point NUC and binning) to scenes with U*, "
       "the URA decoder or F*",
       {"reconstruct", "flat_field", "geometry"},
       {"bfgs-fit", "ura", "tikhonov", "sensor-sim"},
       "reconstruct.h5",
       "reconstruct/2",
       {{"input",
         "frames to reconstruct (file, directory, glob or file.h5:/dataset); overrides "
         "reconstruct.input, and the outputs go beside the run's own (see --output)"},
        {"output",
         "DIR: where an --input run writes reconstruct.h5, reconstruct/ and nuc.h5 (default "
         "<artifacts>/reconstruct-input/<input name>)"}}},
      {"kaist-sample",
       "1",
       "a small KAIST-layout sample of procedural thermal scenes with annotated people",
       {"kaist_sample", "noise"},
       {},
       "kaist_sample.h5",
       "kaist-sample/1"},
      {"kaist-synth",
       "1",
       "lensless KAIST: crops through F with noise, reconstructed with U*, with annotations",
       {"kaist_synth", "noise"},
       {"kirchhoff-sim", "bfgs-fit", "tikhonov", "kaist-sample"},
       "kaist_synth.h5",
       "kaist-synth/1"},
      {"mtf",
       "1",
       "MTF against incidence angle: slanted edges through F with noise, reconstructed with U* "
       "(or F*, or directly: mtf.decoder)",
       {"mtf", "noise"},
       {"fzp-mask", "kirchhoff-sim", "bfgs-fit", "tikhonov"},
       "mtf.h5",
       "mtf/1"},
      // Not in the default DAG: `make -f Makefile.pipeline lens-mtf` (pipelines/targets.mk).
      {"lens-mtf",
       "1",
       "MTF against angle of a lens or pinhole camera, decoded directly, from the columns of F "
       "it needs",
       {"mtf", "noise", "geometry", "spectrum", "simulation"},
       {"fzp-mask"},
       "lens_mtf.h5",
       "mtf/1"},
      // Not in the default DAG: `make -f Makefile.pipeline study-mtf` (pipelines/studies.mk).
      {"mtf-compare",
       "1",
       "mask designs compared by MTF against angle, and the paper's claims checked",
       {"mtf_compare"},
       {},
       "mtf_study.h5",
       "mtf-compare/1"},
      // Not in the default DAG: `make -f Makefile.pipeline study-design`.
      {"design-study",
       "1",
       "mask designs compared from columns of F on demand: optics per angle and the "
       "optics-limited MTF (oracle-support Tikhonov), the paper's claims",
       {"design_study", "mtf"},
       {},
       "design_study.h5",
       "design-study/1",
       {{"shard",
         "I/N: only compute (into each run's column cache) the study's columns k with k mod N = I; "
         "a run without it scores"},
        {"check-shards",
         "N: print the indices of the shards of N whose columns the caches do not hold yet, one "
         "line; what is missing on stderr"}}},
      // Not in the default DAG: `make -f Makefile.pipeline study-misalignment`.
      {"misalignment",
       "1",
       "CW-SSIM of nominal-U* reconstructions of a camera with mask shift, gap change or roll",
       {"misalignment", "geometry", "spectrum", "simulation", "noise"},
       {"fzp-mask", "kirchhoff-sim", "bfgs-fit"},
       "misalignment.h5",
       "misalignment/1",
       {{"shard",
         "I/N: only simulate (and cache in misalignment_cache/) the perturbed F's k with "
         "k mod N = I; a run without it scores them"},
        {"check-shards",
         "N: print the indices of the shards of N whose perturbed columns the cache does not "
         "hold yet, one line; what is missing on stderr"}}},
      // Not in the default DAG: `make -f Makefile.pipeline calibrate CAPTURES=DIR`.
      {"calibrate",
       "1",
       "the camera as assembled (mask shift, gap, roll) fitted to captured point-source frames, "
       "and its as-built config",
       {"calibrate", "geometry", "spectrum", "simulation", "noise", "flat_field", "sensor_sim"},
       {"fzp-mask"},
       "calibrate.h5",
       "calibrate/1",
       {{"captures",
         "DIR: the capture folder (captures.json, the frames, the flats; docs/calibration.md)"},
        {"make-captures",
         "DIR: write synthetic captures of the camera perturbed by calibrate.synthetic into the "
         "new folder DIR instead of fitting"}}},
      // Not in the default DAG: `make -f Makefile.pipeline report` (pipelines/targets.mk).
      {"report",
       "1",
       "self-contained HTML report of a run: camera, PSFs, mu sweep, U* quality, MTF, studies, "
       "run times",
       {},
       {"ura", "fzp-mask", "kirchhoff-sim", "tikhonov", "bfgs-fit", "reconstruct", "mtf",
        "lens-mtf", "misalignment", "calibrate", "kaist-synth", "kaist-eval"},
       "report.h5",
       "report/1"},
      // Not in the default DAG: `make -f Makefile.pipeline kaist-eval` (pipelines/targets.mk).
      {"kaist-eval",
       "1",
       "KAIST / Caltech log-average miss rate of detectors over the nine standard settings",
       {"kaist_eval"},
       {},
       "kaist_eval.h5",
       "kaist-eval/1",
       {{"detections", "comma-separated detection files (overrides kaist_eval.detections)"}}},
  };
  return stages;
}

const std::vector<std::string>& main_pipeline_stages() {
  // `make -f Makefile.pipeline` (target all) runs these; the studies, report and kaist-eval are
  // their own targets (pipelines/studies.mk, pipelines/targets.mk).
  static const std::vector<std::string> names = {
      "ura",        "fzp-mask",    "kirchhoff-sim", "tikhonov",    "bfgs-fit",
      "sensor-sim", "reconstruct", "kaist-sample",  "kaist-synth", "mtf"};
  return names;
}

std::string main_pipeline_make_rules() {
  std::string text =
      "# Generated by `lwir-<stage> --print-dag` from common/pipeline/stage_registry.cpp (each\n"
      "# stage's inputs and artifact are declared there only); Makefile.pipeline includes it.\n";
  for (const auto& name : main_pipeline_stages()) {
    const auto& stage = stage_info(name);
    std::string upstream;
    for (const auto& input : stage.inputs) {
      if (!upstream.empty()) upstream += ' ';
      upstream += input;
    }
    // A stage that checks and merges its own shards can run as a scheduler's job array.
    const bool splits =
        std::any_of(stage.options.begin(), stage.options.end(),
                    [](const auto& option) { return option.first == "check-shards"; });
    text += fmt::format("$(eval $(call lwir_stage,{},{},{}{}))\n", stage.name, upstream,
                        stage.artifact, splits ? ",shards" : "");
  }
  return text;
}

const StageInfo& stage_info(const std::string& name) {
  for (const auto& stage : all_stages())
    if (stage.name == name) return stage;
  throw InternalError("unknown stage '" + name + "'");
}

const config::SectionRegistry& section_registry() {
  static const config::SectionRegistry registry = {
      {"ura", [](config::ConfigNode& node) { ura::parse_ura_config(node); }},
      {"geometry", [](config::ConfigNode& node) { optics::parse_geometry_config(node); }},
      {"mask", [](config::ConfigNode& node) { optics::parse_mask_config(node); }},
      {"spectrum", [](config::ConfigNode& node) { optics::parse_spectrum_config(node); }},
      {"simulation", [](config::ConfigNode& node) { optics::parse_simulation_config(node); }},
      {"tikhonov", [](config::ConfigNode& node) { recon::parse_tikhonov_config(node); }},
      {"noise", [](config::ConfigNode& node) { recon::parse_noise_config(node); }},
      {"ustar", [](config::ConfigNode& node) { recon::parse_ustar_config(node); }},
      {"quality", [](config::ConfigNode& node) { recon::parse_quality_config(node); }},
      {"sensor_sim", [](config::ConfigNode& node) { bolometer::parse_sensor_sim_config(node); }},
      {"flat_field", [](config::ConfigNode& node) { bolometer::parse_flat_field_config(node); }},
      {"reconstruct", [](config::ConfigNode& node) { recon::parse_reconstruct_config(node); }},
      {"kaist_sample", [](config::ConfigNode& node) { kaist::parse_sample_config(node); }},
      {"kaist_synth", [](config::ConfigNode& node) { kaist::parse_synth_config(node); }},
      {"kaist_eval", [](config::ConfigNode& node) { kaist::parse_eval_config(node); }},
      {"mtf", [](config::ConfigNode& node) { analysis::parse_mtf_config(node); }},
      {"mtf_compare",
       [](config::ConfigNode& node) { analysis::parse_mtf_comparison_config(node); }},
      {"misalignment", [](config::ConfigNode& node) { analysis::parse_misalignment_config(node); }},
      {"calibrate", [](config::ConfigNode& node) { analysis::parse_calibration_config(node); }},
      {"design_study", [](config::ConfigNode& node) { analysis::parse_design_study_config(node); }},
  };
  return registry;
}

namespace {
// The pattern shape and the geometry, for the rules that need both (nullopt if either is absent).
std::optional<std::pair<ura::UraConfig, optics::GeometryConfig>> pattern_and_geometry(
    config::RunConfig& config) {
  if (!config.has_section("geometry") || !config.has_section("ura")) return std::nullopt;
  auto ura_node = config.section("ura", "the config check");
  auto geometry_node = config.section("geometry", "the config check");
  return std::make_pair(ura::parse_ura_config(ura_node),
                        optics::parse_geometry_config(geometry_node));
}
}  // namespace

const std::vector<config::CrossCheck>& cross_checks() {
  static const std::vector<config::CrossCheck> checks = {
      // An as-built config still describes the camera it was fitted for.
      [](config::RunConfig& config) { analysis::check_as_built_config(config); },
      // The mask kind must suit the pattern family.
      [](config::RunConfig& config) {
        if (!config.has_section("mask") || !config.has_section("ura")) return;
        auto mask_node = config.section("mask", "the config check");
        auto ura_node = config.section("ura", "the config check");
        const auto mask = optics::parse_mask_config(mask_node);
        const auto pattern = ura::parse_ura_config(ura_node);
        if ((mask.kind == optics::MaskKind::mura) !=
                (pattern.family == ura::ApertureFamily::mura) ||
            (mask.is_lens() && !pattern.single_aperture()))
          throw ConfigError(fmt::format(
              "{}: mask.kind: \"{}\" does not fit ura.family \"{}\" (mura masks need a MURA "
              "pattern; fresnel-lens needs \"single\", one aperture on the axis; fzp, "
              "fzp-untuned, pinhole and binary take a Singer URA or \"single\")",
              config.file_path(), mask.kind_name(),
              name_of(pattern.family, ura::kApertureFamilyNames)));
      },
      // The active area of width x height binned cells must fit the bolometer.
      [](config::RunConfig& config) {
        const auto both = pattern_and_geometry(config);
        if (!both) return;
        const auto& [pattern, geometry] = *both;
        if (pattern.width * geometry.binning > geometry.sensor_width_px ||
            pattern.height * geometry.binning > geometry.sensor_height_px)
          throw ConfigError(fmt::format(
              "{}: geometry.sensor_width_px: the active area of {}x{} cells binned {}x{} needs "
              "{}x{} pixels, more than the {}x{} sensor",
              config.file_path(), pattern.width, pattern.height, geometry.binning, geometry.binning,
              pattern.width * geometry.binning, pattern.height * geometry.binning,
              geometry.sensor_width_px, geometry.sensor_height_px));
      },
      // Every simulated gap (the run's, and each of the misalignment study's) must stay
      // positive: checked here so that every stage refuses it, not only the one that simulates.
      [](config::RunConfig& config) {
        if (!config.has_section("geometry")) return;
        auto geometry_node = config.section("geometry", "the config check");
        const auto geometry = optics::parse_geometry_config(geometry_node);
        const auto refuse = [&](const std::string& key, double change_um) {
          if (!optics::leaves_a_gap(geometry, change_um))
            throw ConfigError(
                fmt::format("{}: {}: {} um leaves no gap (geometry.mask_distance_um is {} um)",
                            config.file_path(), key, change_um, geometry.mask_distance_um));
        };
        if (config.has_section("simulation")) {
          auto node = config.section("simulation", "the config check");
          refuse("simulation.gap_change_um",
                 optics::parse_simulation_config(node).assembly.gap_change_um);
        }
        if (config.has_section("misalignment")) {
          auto node = config.section("misalignment", "the config check");
          for (double change_um : analysis::parse_misalignment_config(node).gap_changes_um)
            refuse("misalignment.gap_changes_um", change_um);
        }
      },
      // The misalignment study's target patch must fit the camera's grid of cells.
      [](config::RunConfig& config) {
        if (!config.has_section("misalignment") || !config.has_section("ura")) return;
        auto node = config.section("misalignment", "the config check");
        const auto study = analysis::parse_misalignment_config(node);
        auto ura_node = config.section("ura", "the config check");
        const auto pattern = ura::parse_ura_config(ura_node);
        if (study.target_width > pattern.width || study.target_height > pattern.height)
          throw ConfigError(
              fmt::format("{}: misalignment.target_cells: {}x{} cells exceed the camera's {}x{}",
                          config.file_path(), study.target_width, study.target_height,
                          pattern.width, pattern.height));
      },
      // The field of view must stay well inside the hemisphere: at the corner direction the
      // simulation's propagation period and the angular fall-off grow without bound.
      [](config::RunConfig& config) {
        const auto both = pattern_and_geometry(config);
        if (!both) return;
        const auto& [pattern, geometry] = *both;
        const optics::CameraGeometry camera(geometry, pattern.width, pattern.height);
        const double tx = camera.direction_tangent_x(pattern.width - 1);
        const double ty = camera.direction_tangent_y(pattern.height - 1);
        const double corner_deg = std::atan(std::hypot(tx, ty)) * 180 / std::numbers::pi;
        if (corner_deg > 80)
          throw ConfigError(fmt::format(
              "{}: geometry.mask_distance_um: {} um gives a {:.1f} x {:.1f} degree field of view "
              "with corner directions {:.1f} degrees off axis (at most 80); move the mask further "
              "from the sensor",
              config.file_path(), camera.config().mask_distance_um, camera.horizontal_fov_deg(),
              camera.vertical_fov_deg(), corner_deg));
      },
  };
  return checks;
}

const std::vector<EnvironmentOverride>& environment_overrides() {
  static const std::vector<EnvironmentOverride> overrides = {
      {"KAIST_ROOT", "kaist_synth", "kaist_root"},
  };
  return overrides;
}

config::RunConfig load_config(const std::string& path) {
  std::vector<config::ValueOverride> values;
  for (const auto& entry : environment_overrides())
    if (const char* value = std::getenv(entry.variable); value && *value)
      values.push_back({entry.section, entry.key, value,
                        fmt::format("the environment variable {}", entry.variable)});
  return config::load_run_config(path, section_registry(), cross_checks(), values);
}

}  // namespace lwir::pipeline
