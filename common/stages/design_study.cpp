#include "common/stages/design_study.h"

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "common/analysis/design_study.h"
#include "common/analysis/mtf_comparison.h"
#include "common/cli/shard.h"
#include "common/core/errors.h"
#include "common/io/atomic_file.h"
#include "common/io/curve_plot.h"
#include "common/logging/log.h"
#include "common/schemas/table_artifacts.h"
#include "common/stages/design_study_outcome.h"

namespace lwir::stages {
namespace {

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

// `--shard I/N` or `--check-shards N`: the study's columns into the runs' caches, or what they
// lack; no scores.
void fill_shards(cli::StageContext& context, const analysis::DesignStudyConfig& study,
                 const analysis::MtfStudyConfig& mtf, const std::string& check,
                 const cli::Shard& shard) {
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
}

// Optics: one PNG per metric, every design and direction.
void write_optics_plots(cli::StageContext& context, const analysis::DesignStudyConfig& study,
                        const std::vector<DesignOutcome>& outcomes) {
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
}

// The study's tables as they are built design by design: the CSV, the JSON designs, the MTF
// panels (one per design, and MTF50 against angle) and the designs the claims are judged on.
struct DesignTables {
  std::string csv =
      "design,run,kind,direction,angle_deg,status,spots,spot_power,background,modulation,"
      "spot_fraction,mtf50_cycles_per_cell,mtf50_std_cycles_per_cell,mtf50_cycles_per_degree,"
      "mu_relative,full_fstar_mtf50_cycles_per_cell,full_ustar_mtf50_cycles_per_cell,"
      "netd_mk\n";
  nlohmann::json designs_json = nlohmann::json::array();
  std::vector<io::CurvePlot> panels;
  io::CurvePlot mtf50_panel = angle_axes("Optics-limited MTF50", "MTF50 (cycles per degree)");
  std::vector<analysis::DesignResult> designs;
};

nlohmann::json optics_rows(const DesignOutcome& outcome, std::string& csv) {
  nlohmann::json optics_json = nlohmann::json::array();
  for (const auto& row : outcome.optics) {
    csv += fmt::format("{},{},optics,{},{:g},{},{},{:.6g},{:.6g},{:.6g},{:.6g},,,,,,,\n",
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
  return optics_json;
}

void add_design(const DesignOutcome& outcome, DesignTables& tables) {
  auto panel = io::mtf_curve_axes(
      fmt::format("{} ({}x{} cells)", outcome.design, outcome.width, outcome.height));
  analysis::DesignResult design{outcome.design, outcome.run, {}};
  std::map<std::string, io::Curve> mtf50_curves;
  const nlohmann::json optics_json = optics_rows(outcome, tables.csv);
  nlohmann::json mtf_json = nlohmann::json::array();
  for (const auto& row : outcome.mtf) {
    const bool measured = row.status == "measured";
    const double per_degree = measured ? row.curve.mtf50 / row.point.degrees_per_cell : 0;
    const double netd_k = row.noise_std * outcome.kelvin_per_unit;
    tables.csv += fmt::format(
        "{},{},mtf,{},{:g},{},,,,,,{:.4f},{:.4f},{:.4f},{:.3g},{:.4f},{:.4f},{}\n", outcome.design,
        outcome.run, row.point.direction, row.point.angle_deg, row.status, row.curve.mtf50,
        row.mtf50_std, per_degree, row.mu_relative, row.fstar_mtf50, row.ustar_mtf50,
        measured ? fmt::format("{:.1f}", 1e3 * netd_k) : std::string());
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
                        {"noise_std", row.noise_std},
                        {"netd_k", netd_k},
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
    tables.mtf50_panel.y_max = std::max(tables.mtf50_panel.y_max, 1.1 * per_degree);
  }
  for (auto& entry : mtf50_curves) tables.mtf50_panel.curves.push_back(entry.second);
  tables.panels.push_back(panel);
  tables.designs.push_back(design);
  tables.designs_json.push_back(
      {{"design", outcome.design},
       {"run", outcome.run},
       {"cells", {outcome.width, outcome.height}},
       {"full_scale_signal_estimate", outcome.full_scale},
       {"full_scale_signal_exact", outcome.full_scale_exact},
       {"noise_sigma", outcome.sigma},
       {"kelvin_per_unit", outcome.kelvin_per_unit},
       {"raw_noise_centre", outcome.raw_noise_centre},
       {"raw_netd_k_centre", outcome.raw_noise_centre * outcome.kelvin_per_unit},
       {"seconds", outcome.seconds},
       {"columns_simulated", outcome.counts.simulated},
       {"columns_reused", outcome.counts.reused},
       {"columns_from", outcome.columns_from},
       {"optics", optics_json},
       {"mtf", mtf_json}});
}

// The paper's claims judged on the oracle MTF50s, then the JSON, CSV, the MTF figure and the
// artifact.
void write_tables(cli::StageContext& context, const analysis::DesignStudyConfig& study,
                  DesignTables& tables) {
  if (tables.mtf50_panel.y_max <= 0) tables.mtf50_panel.y_max = 1;
  tables.panels.push_back(tables.mtf50_panel);
  analysis::MtfComparisonConfig claims_config;
  claims_config.uniformity_max_over_min = study.uniformity_max_over_min;
  claims_config.large_angle_deg = study.large_angle_deg;
  claims_config.max_relative_spread = study.max_relative_spread;
  const auto claims = analysis::check_paper_claims(tables.designs, claims_config);
  for (const auto& claim : claims)
    logging::log_info("{}: {} ({})", claim.claim, claim.verdict, claim.evidence);
  const nlohmann::json document = {{"designs", tables.designs_json},
                                   {"claims", analysis::claims_to_json(claims)}};
  io::write_text_atomically(context.side_output("design_study.json"), document.dump(1));
  io::write_text_atomically(context.side_output("design_study.csv"), tables.csv);
  io::write_curve_plot_grid(context.side_output("design_mtf.png").string(), tables.panels);
  schemas::write_design_study_artifact(context.output_path(context.stage().artifact).string(),
                                       document, context.provenance());
}

}  // namespace

void run_design_study(cli::StageContext& context) {
  const auto study = context.parse("design_study", analysis::parse_design_study_config);
  const auto mtf = context.parse("mtf", analysis::parse_mtf_config);
  const std::string check = context.option("check-shards");
  const cli::Shard shard = cli::parse_shard(context.option("shard"));
  if (!check.empty() || shard.count > 1) return fill_shards(context, study, mtf, check, shard);
  std::vector<DesignOutcome> outcomes;
  for (const auto& run : study.runs) outcomes.push_back(study_design(context, study, mtf, run));
  write_optics_plots(context, study, outcomes);
  DesignTables tables;
  for (const auto& outcome : outcomes) add_design(outcome, tables);
  write_tables(context, study, tables);
}

}  // namespace lwir::stages
