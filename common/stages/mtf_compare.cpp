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

}  // namespace

void run_mtf_compare(cli::StageContext& context) {
  const auto config = context.parse("mtf_compare", analysis::parse_mtf_comparison_config);
  std::vector<analysis::DesignResult> designs;
  std::vector<io::CurvePlot> panels;
  // MTF50 against angle, one panel per azimuth: a colour per camera (run), U* solid, F* dashed.
  std::map<std::string, io::CurvePlot> mtf50_panels;
  double mtf50_max = 0;
  int run_index = -1;
  std::string csv =
      "design,decoder,run,direction,angle_deg,status,mtf50_cycles_per_cell,"
      "mtf50_std_cycles_per_cell,mtf50_cycles_per_degree,edge_contrast_k\n";
  // The claims are judged at each run's first edge (5 K under netd); the MTF50s at its other
  // edges (1 K) are listed beside them.
  nlohmann::json other_edges = nlohmann::json::array();
  // With `mtf_compare.mtf` the study measures every run itself, with one set of angles and
  // decoders for all cameras; without, it reads each run's mtf.h5.
  const auto& measure = config.measure;
  std::map<std::string, nlohmann::json> noise_of_run;
  std::map<std::string, double> primary_edge_of_run;
  std::map<std::string, nlohmann::json> netd_of_run;  // decoder: {centre_k, edge_k, draws}
  for (const auto& run_config : config.runs) {
    const std::string run = std::filesystem::path(run_config).stem().string();
    ++run_index;
    const auto run_dir = std::filesystem::path(config.artifacts_root) / run;
    auto run_settings = pipeline::load_config(run_config);
    auto ura_node = run_settings.section("ura", "mtf-compare");
    const bool one_aperture = ura::parse_ura_config(ura_node).single_aperture();
    // The noise rule each camera was measured (and its decoders fitted) under: relative to its
    // own light, or one absolute sigma for all (docs/studies.md).
    recon::NoiseConfig noise;
    if (measure || run_settings.has_section("noise")) {
      auto noise_node = run_settings.section("noise", "mtf-compare");
      noise = recon::parse_noise_config(noise_node);
    }
    noise_of_run[run] = noise.to_json();
    logging::log_info("{}: noise {}", run, noise.describe());
    const nlohmann::json table =
        run_mtf_table(context, run_config, run_dir, run_settings, one_aperture, measure, noise);
    // One design per decoder of the run (an mtf.h5 of before mtf.decoders: U*).
    std::map<recon::DecoderKind, analysis::DesignResult> by_decoder;
    std::map<recon::DecoderKind, io::CurvePlot> panel_of;
    std::map<recon::DecoderKind, std::map<std::string, io::Curve>> mtf50_curves;
    std::vector<recon::DecoderKind> order;
    // A colour per angle in the panels (the run's angles, whatever each point's status, so
    // that a colour means one angle in every panel), a line style per azimuth.
    std::vector<double> angles;
    for (const auto& row : table.at("points")) angles.push_back(row.at("angle_deg").get<double>());
    std::sort(angles.begin(), angles.end());
    angles.erase(std::unique(angles.begin(), angles.end()), angles.end());
    const double primary_edge_k =
        table.at("points").empty() ? 0.0 : table.at("points")[0].value("edge_contrast_k", 0.0);
    primary_edge_of_run[run] = primary_edge_k;
    netd_of_run[run] = table.value("netd_k", nlohmann::json::object());
    for (const auto& [name, figure] : netd_of_run[run].items())
      logging::log_info("{}: {} NETD {:.0f} mK at the centre", run,
                        recon::decoder_label(row_decoder(name, run)),
                        1e3 * figure.at("centre_k").get<double>());
    if (primary_edge_k > 0)
      logging::log_info("{}: claims judged at its {:g} K edge (its other edges listed beside)", run,
                        primary_edge_k);
    for (const auto& row : table.at("points")) {
      const auto decoder = row_decoder(row.value("decoder", std::string("ustar")), run);
      const double edge_k = row.value("edge_contrast_k", 0.0);
      csv += fmt::format("{},{},{},{},{:g},{},{:.4f},{:.4f},{:.4f},{:g}\n",
                         table.at("design").get<std::string>(), recon::decoder_name(decoder), run,
                         row.at("direction").get<std::string>(), row.at("angle_deg").get<double>(),
                         row.at("status").get<std::string>(),
                         row.at("mtf50_cycles_per_cell").get<double>(),
                         row.at("mtf50_std_cycles_per_cell").get<double>(),
                         row.at("mtf50_cycles_per_degree").get<double>(), edge_k);
      if (edge_k != primary_edge_k) {
        other_edges.push_back({{"run", run},
                               {"decoder", recon::decoder_name(decoder)},
                               {"edge_contrast_k", edge_k},
                               {"direction", row.at("direction")},
                               {"angle_deg", row.at("angle_deg")},
                               {"status", row.at("status")},
                               {"mtf50_cycles_per_cell", row.at("mtf50_cycles_per_cell")},
                               {"mtf50_std_cycles_per_cell", row.at("mtf50_std_cycles_per_cell")}});
        continue;
      }
      if (!by_decoder.count(decoder)) {
        order.push_back(decoder);
        by_decoder[decoder] = {table.at("design").get<std::string>(), run, {}, decoder};
        // The run names the camera (the design alone does not tell tuned runs apart); a short
        // title fits the panel.
        panel_of[decoder] = io::mtf_curve_axes(fmt::format(
            "{}: {}, {} ({}x{})", run, design_short_name(table), recon::decoder_label(decoder),
            table.at("cells")[0].get<int>(), table.at("cells")[1].get<int>()));
      }
      auto& design = by_decoder[decoder];
      analysis::DesignMtf50 point;
      point.direction = row.at("direction").get<std::string>();
      point.angle_deg = row.at("angle_deg").get<double>();
      point.measured = row.at("status").get<std::string>() == "measured";
      point.outside_field = row.at("status").get<std::string>() == "outside field of view";
      point.cycles_per_cell = row.at("mtf50_cycles_per_cell").get<double>();
      point.cycles_per_degree = row.at("mtf50_cycles_per_degree").get<double>();
      point.spread_cycles_per_cell = row.at("mtf50_std_cycles_per_cell").get<double>();
      design.points.push_back(point);
      if (!point.measured) continue;
      const bool diagonal = point.direction == "diagonal";
      panel_of[decoder].curves.push_back(
          {fmt::format("{} {:g} deg", point.direction, point.angle_deg),
           row.at("frequency_cycles_per_cell").get<std::vector<double>>(),
           row.at("mtf").get<std::vector<double>>(), diagonal,
           int(std::lower_bound(angles.begin(), angles.end(), point.angle_deg) - angles.begin())});
      auto& curve = mtf50_curves[decoder][point.direction];
      curve.label = fmt::format("{}, {}", run, recon::decoder_label(decoder));
      curve.dashed = decoder == recon::DecoderKind::fstar;
      curve.colour = run_index;
      curve.x.push_back(point.angle_deg);
      curve.y.push_back(point.cycles_per_degree);
      mtf50_max = std::max(mtf50_max, 1.1 * point.cycles_per_degree);
    }
    for (const auto& decoder : order) {
      for (auto& [direction, curve] : mtf50_curves[decoder]) {
        auto& panel = mtf50_panels[direction];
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
      panels.push_back(panel_of[decoder]);
      designs.push_back(by_decoder[decoder]);
    }
  }
  std::vector<io::CurvePlot> summary;  // horizontal first, then the other azimuths
  for (auto& [direction, panel] : mtf50_panels) {
    panel.y_max = mtf50_max > 0 ? mtf50_max : 1;
    summary.insert(direction == "horizontal" ? summary.begin() : summary.end(), panel);
  }

  const auto claims = analysis::check_paper_claims_per_decoder(designs, config);
  for (const auto& claim : claims)
    logging::log_info("{}: {} ({})", claim.claim, claim.verdict, claim.evidence);
  const auto document =
      study_document(designs, claims, other_edges, noise_of_run, primary_edge_of_run, netd_of_run);
  io::write_text_atomically(context.side_output("mtf_study.json"), document.dump(1));
  io::write_text_atomically(context.side_output("mtf_study.csv"), csv);
  io::write_curve_plot_grid(context.side_output("mtf_study.png").string(), panels);
  if (!summary.empty())
    io::write_curve_plot_grid(context.side_output("mtf50_against_angle.png").string(), summary);
  schemas::write_mtf_compare_artifact(context.output_path(context.stage().artifact).string(),
                                      document, context.provenance());
}

}  // namespace lwir::stages
