#include "common/stages/mtf_compare.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/analysis/mtf_comparison.h"
#include "common/config/run_config.h"
#include "common/core/errors.h"
#include "common/io/atomic_file.h"
#include "common/io/curve_plot.h"
#include "common/logging/log.h"
#include "common/pipeline/stage_registry.h"
#include "common/recon/measurement.h"
#include "common/schemas/mtf_artifact.h"
#include "common/schemas/table_artifacts.h"
#include "common/stages/camera_mtf.h"
#include "common/stages/mtf_results.h"
#include "common/ura/ura_config.h"

namespace lwir::stages {
namespace {

// The design without its qualifier: "fresnel-lens (HDPE profile)" -> "fresnel-lens".
std::string design_short_name(const nlohmann::json& table) {
  const auto design = table.at("design").get<std::string>();
  return design.substr(0, design.find(" ("));
}

// A decoder named in a run's mtf table (mtf.h5, lens-mtf.h5).
recon::DecoderKind row_decoder(const std::string& name, const std::string& run) {
  const auto kind = value_named(name, recon::kDecoderKindNames);
  if (!kind)
    throw RuntimeError(fmt::format("{}: its MTF table names an unknown decoder \"{}\"", run, name));
  return *kind;
}

// A run's MTF table: measured here with mtf_compare.mtf (one set of angles and decoders for all
// cameras: a camera of one aperture decoded directly from columns of F, the others with U* and
// F* from the whole F), else read from its own mtf.h5 (lens-mtf.h5).
nlohmann::json run_mtf_table(cli::StageContext& context, const std::string& run_config,
                             const std::filesystem::path& run_dir, config::RunConfig& run_settings,
                             bool one_aperture,
                             const std::optional<analysis::MtfStudyConfig>& measure,
                             const recon::NoiseConfig& noise) {
  if (!measure)
    return schemas::read_mtf_table(
        context.open_run_input(run_config, run_dir, one_aperture ? "lens-mtf" : "mtf"));
  const CameraMtfInputs inputs{
      [&](const std::string& stage) { return context.open_run_input(run_config, run_dir, stage); },
      &run_settings, run_dir};
  auto settings = *measure;
  if (one_aperture) {
    settings.decoders = {recon::DecoderKind::direct};
    return mtf_table(columns_mtf(inputs, settings, noise), settings);
  }
  std::erase(settings.decoders, recon::DecoderKind::direct);
  if (settings.decoders.empty()) settings.decoders = {recon::DecoderKind::ustar};
  return mtf_table(whole_f_mtf(inputs, settings, noise), settings);
}

// mtf_study.json (docs/artifacts.md): each design's points, its noise, edge and NETD, the other
// edges' points and the claims.
nlohmann::json study_document(const std::vector<analysis::DesignResult>& designs,
                              const std::vector<analysis::ClaimCheck>& claims,
                              const nlohmann::json& other_edges,
                              std::map<std::string, nlohmann::json>& noise_of_run,
                              std::map<std::string, double>& primary_edge_of_run,
                              std::map<std::string, nlohmann::json>& netd_of_run) {
  nlohmann::json designs_json = nlohmann::json::array();
  for (const auto& design : designs) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& point : design.points)
      points.push_back({{"direction", point.direction},
                        {"angle_deg", point.angle_deg},
                        {"measured", point.measured},
                        {"mtf50_cycles_per_cell", point.cycles_per_cell},
                        {"mtf50_std_cycles_per_cell", point.spread_cycles_per_cell},
                        {"mtf50_cycles_per_degree", point.cycles_per_degree}});
    designs_json.push_back({{"design", design.design},
                            {"decoder", recon::decoder_name(design.decoder)},
                            {"run", design.run},
                            {"noise", noise_of_run[design.run]},
                            {"edge_contrast_k", primary_edge_of_run[design.run]},
                            {"netd_k", netd_of_run[design.run].value(
                                           recon::decoder_name(design.decoder), nlohmann::json())},
                            {"points", points}});
  }
  return {{"designs", designs_json},
          {"other_edges", other_edges},
          {"claims", analysis::claims_to_json(claims)}};
}

// What the study gathers run by run: the designs the claims are judged on (one per run and
// decoder), the MTF panels, MTF50 against angle per azimuth, the CSV, the points at other edges
// and each run's noise rule, primary edge and NETD.
struct StudyTables {
  std::vector<analysis::DesignResult> designs;
  std::vector<io::CurvePlot> panels;
  // MTF50 against angle, one panel per azimuth: a colour per camera (run), U* solid, F* dashed.
  std::map<std::string, io::CurvePlot> mtf50_panels;
  double mtf50_max = 0;
  std::string csv =
      "design,decoder,run,direction,angle_deg,status,mtf50_cycles_per_cell,"
      "mtf50_std_cycles_per_cell,mtf50_cycles_per_degree,edge_contrast_k\n";
  // The claims are judged at each run's first edge (5 K under netd); the MTF50s at its other
  // edges (1 K) are listed beside them.
  nlohmann::json other_edges = nlohmann::json::array();
  std::map<std::string, nlohmann::json> noise_of_run;
  std::map<std::string, double> primary_edge_of_run;
  std::map<std::string, nlohmann::json> netd_of_run;  // decoder: {centre_k, edge_k, draws}
};

// One run's MTF table: measured here with `mtf_compare.mtf` (one set of angles and decoders for
// all cameras), else its mtf.h5; under the noise rule the camera was measured (and its decoders
// fitted) under.
nlohmann::json read_run(cli::StageContext& context, const analysis::MtfComparisonConfig& config,
                        const std::string& run_config, StudyTables& tables) {
  const std::string run = std::filesystem::path(run_config).stem().string();
  const auto run_dir = std::filesystem::path(config.artifacts_root) / run;
  auto run_settings = pipeline::load_config(run_config);
  auto ura_node = run_settings.section("ura", "mtf-compare");
  const bool one_aperture = ura::parse_ura_config(ura_node).single_aperture();
  recon::NoiseConfig noise;
  if (config.measure || run_settings.has_section("noise")) {
    auto noise_node = run_settings.section("noise", "mtf-compare");
    noise = recon::parse_noise_config(noise_node);
  }
  tables.noise_of_run[run] = noise.to_json();
  logging::log_info("{}: noise {}", run, noise.describe());
  return run_mtf_table(context, run_config, run_dir, run_settings, one_aperture, config.measure,
                       noise);
}

// One run's designs (one per decoder; an mtf.h5 of before mtf.decoders: U*), as they are built.
struct RunDesigns {
  std::map<recon::DecoderKind, analysis::DesignResult> by_decoder;
  std::map<recon::DecoderKind, io::CurvePlot> panel_of;
  std::map<recon::DecoderKind, std::map<std::string, io::Curve>> mtf50_curves;
  std::vector<recon::DecoderKind> order;
  std::vector<double> angles;  // the run's angles, sorted: a colour per angle in every panel
};

void add_point(const nlohmann::json& table, const nlohmann::json& row, const std::string& run,
               int run_index, double primary_edge_k, RunDesigns& designs, StudyTables& tables) {
  const auto decoder = row_decoder(row.value("decoder", std::string("ustar")), run);
  const double edge_k = row.value("edge_contrast_k", 0.0);
  tables.csv += fmt::format("{},{},{},{},{:g},{},{:.4f},{:.4f},{:.4f},{:g}\n",
                            table.at("design").get<std::string>(), recon::decoder_name(decoder),
                            run, row.at("direction").get<std::string>(),
                            row.at("angle_deg").get<double>(), row.at("status").get<std::string>(),
                            row.at("mtf50_cycles_per_cell").get<double>(),
                            row.at("mtf50_std_cycles_per_cell").get<double>(),
                            row.at("mtf50_cycles_per_degree").get<double>(), edge_k);
  if (edge_k != primary_edge_k) {
    tables.other_edges.push_back(
        {{"run", run},
         {"decoder", recon::decoder_name(decoder)},
         {"edge_contrast_k", edge_k},
         {"direction", row.at("direction")},
         {"angle_deg", row.at("angle_deg")},
         {"status", row.at("status")},
         {"mtf50_cycles_per_cell", row.at("mtf50_cycles_per_cell")},
         {"mtf50_std_cycles_per_cell", row.at("mtf50_std_cycles_per_cell")}});
    return;
  }
  if (!designs.by_decoder.count(decoder)) {
    designs.order.push_back(decoder);
    designs.by_decoder[decoder] = {table.at("design").get<std::string>(), run, {}, decoder};
    // The run names the camera (the design alone does not tell tuned runs apart); a short
    // title fits the panel.
    designs.panel_of[decoder] = io::mtf_curve_axes(fmt::format(
        "{}: {}, {} ({}x{})", run, design_short_name(table), recon::decoder_label(decoder),
        table.at("cells")[0].get<int>(), table.at("cells")[1].get<int>()));
  }
  auto& design = designs.by_decoder[decoder];
  analysis::DesignMtf50 point;
  point.direction = row.at("direction").get<std::string>();
  point.angle_deg = row.at("angle_deg").get<double>();
  point.measured = row.at("status").get<std::string>() == "measured";
  point.outside_field = row.at("status").get<std::string>() == "outside field of view";
  point.cycles_per_cell = row.at("mtf50_cycles_per_cell").get<double>();
  point.cycles_per_degree = row.at("mtf50_cycles_per_degree").get<double>();
  point.spread_cycles_per_cell = row.at("mtf50_std_cycles_per_cell").get<double>();
  design.points.push_back(point);
  if (!point.measured) return;
  const bool diagonal = point.direction == "diagonal";
  const auto& angles = designs.angles;
  designs.panel_of[decoder].curves.push_back(
      {fmt::format("{} {:g} deg", point.direction, point.angle_deg),
       row.at("frequency_cycles_per_cell").get<std::vector<double>>(),
       row.at("mtf").get<std::vector<double>>(), diagonal,
       int(std::lower_bound(angles.begin(), angles.end(), point.angle_deg) - angles.begin())});
  auto& curve = designs.mtf50_curves[decoder][point.direction];
  curve.label = fmt::format("{}, {}", run, recon::decoder_label(decoder));
  curve.dashed = decoder == recon::DecoderKind::fstar;
  curve.colour = run_index;
  curve.x.push_back(point.angle_deg);
  curve.y.push_back(point.cycles_per_degree);
  tables.mtf50_max = std::max(tables.mtf50_max, 1.1 * point.cycles_per_degree);
}

void add_run(const std::string& run_config, int run_index, const nlohmann::json& table,
             StudyTables& tables) {
  const std::string run = std::filesystem::path(run_config).stem().string();
  RunDesigns designs;
  for (const auto& row : table.at("points"))
    designs.angles.push_back(row.at("angle_deg").get<double>());
  auto& angles = designs.angles;
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end()), angles.end());
  const double primary_edge_k =
      table.at("points").empty() ? 0.0 : table.at("points")[0].value("edge_contrast_k", 0.0);
  tables.primary_edge_of_run[run] = primary_edge_k;
  tables.netd_of_run[run] = table.value("netd_k", nlohmann::json::object());
  for (const auto& [name, figure] : tables.netd_of_run[run].items())
    logging::log_info("{}: {} NETD {:.0f} mK at the centre", run,
                      recon::decoder_label(row_decoder(name, run)),
                      1e3 * figure.at("centre_k").get<double>());
  if (primary_edge_k > 0)
    logging::log_info("{}: claims judged at its {:g} K edge (its other edges listed beside)", run,
                      primary_edge_k);
  for (const auto& row : table.at("points"))
    add_point(table, row, run, run_index, primary_edge_k, designs, tables);
  for (const auto& decoder : designs.order) {
    for (auto& [direction, curve] : designs.mtf50_curves[decoder]) {
      auto& panel = tables.mtf50_panels[direction];
      if (panel.title.empty()) {
        panel.title = "MTF50 against angle, " + direction + " edges";
        panel.x_label = "incidence angle (deg)";
        panel.y_label = "MTF50 (cycles per degree)";
        panel.x_max = 45;
        panel.legend_text_scale = 0.7;
        panel.legend_outside = true;
      }
      panel.curves.push_back(curve);
    }
    tables.panels.push_back(designs.panel_of[decoder]);
    tables.designs.push_back(designs.by_decoder[decoder]);
  }
}

// The claims per decoder, then the JSON, the CSV, the figures and the artifact.
void write_study(cli::StageContext& context, const analysis::MtfComparisonConfig& config,
                 StudyTables& tables) {
  std::vector<io::CurvePlot> summary;  // horizontal first, then the other azimuths
  for (auto& [direction, panel] : tables.mtf50_panels) {
    panel.y_max = tables.mtf50_max > 0 ? tables.mtf50_max : 1;
    summary.insert(direction == "horizontal" ? summary.begin() : summary.end(), panel);
  }
  const auto claims = analysis::check_paper_claims_per_decoder(tables.designs, config);
  for (const auto& claim : claims)
    logging::log_info("{}: {} ({})", claim.claim, claim.verdict, claim.evidence);
  const auto document =
      study_document(tables.designs, claims, tables.other_edges, tables.noise_of_run,
                     tables.primary_edge_of_run, tables.netd_of_run);
  io::write_text_atomically(context.side_output("mtf_study.json"), document.dump(1));
  io::write_text_atomically(context.side_output("mtf_study.csv"), tables.csv);
  io::write_curve_plot_grid(context.side_output("mtf_study.png").string(), tables.panels);
  if (!summary.empty())
    io::write_curve_plot_grid(context.side_output("mtf50_against_angle.png").string(), summary);
  schemas::write_mtf_compare_artifact(context.output_path(context.stage().artifact).string(),
                                      document, context.provenance());
}

}  // namespace

void run_mtf_compare(cli::StageContext& context) {
  const auto config = context.parse("mtf_compare", analysis::parse_mtf_comparison_config);
  StudyTables tables;
  int run_index = 0;
  for (const auto& run_config : config.runs) {
    const auto table = read_run(context, config, run_config, tables);
    add_run(run_config, run_index++, table, tables);
  }
  write_study(context, config, tables);
}

}  // namespace lwir::stages
