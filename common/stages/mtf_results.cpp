#include "common/stages/mtf_results.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "common/analysis/mtf_study.h"
#include "common/core/errors.h"
#include "common/io/atomic_file.h"
#include "common/io/curve_plot.h"
#include "common/io/image_io.h"
#include "common/logging/log.h"
#include "common/optics/imaging_matrix.h"
#include "common/optics/mask_artifact.h"
#include "common/recon/tikhonov.h"
#include "common/schemas/mtf_artifact.h"

namespace lwir::stages {
namespace {

nlohmann::json point_json(const analysis::MtfPoint& point) {
  return {{"decoder", recon::decoder_name(point.decoder)},
          {"direction", point.direction},
          {"angle_deg", point.angle_deg},
          {"edge_contrast_k", point.edge.contrast_k},
          {"edge_background_k", point.edge.background_k},
          {"edge_levels", {point.edge.cold_level, point.edge.hot_level}},
          {"status", analysis::to_string(point.status)},
          {"reason", point.reason},
          {"centre_cell", {point.centre_x, point.centre_y}},
          {"degrees_per_cell", point.degrees_per_cell},
          {"mtf50_cycles_per_cell", point.curve.mtf50},
          {"mtf50_std_cycles_per_cell", point.mtf50_std},
          {"mtf50_cycles_per_degree", point.mtf50_cycles_per_degree()},
          {"frequency_cycles_per_cell", point.curve.frequency},
          {"mtf", point.curve.mtf}};
}

// One tile per point (rows: decoder and direction, columns: angles, all labelled): the first
// noise draw's reconstruction, the measured patch outlined in white, unmeasured points left grey.
void write_edge_sheet(const std::string& path, const std::vector<analysis::MtfPoint>& points,
                      const std::vector<double>& angles_deg, int width, int height) {
  const int scale = std::clamp(768 / width, 1, 6);  // tiles of at most about 768 px
  const int columns = int(angles_deg.size());
  io::ImageGrid grid;
  grid.title = "Slanted-edge targets reconstructed (first noise draw; measured patch outlined)";
  for (double angle : angles_deg) grid.column_labels.push_back(fmt::format("{:g} deg", angle));
  for (std::size_t k = 0; k < points.size(); k += std::size_t(columns))
    grid.row_labels.push_back(recon::decoder_label(points[k].decoder) + " " + points[k].direction +
                              " " + points[k].edge.label());
  grid.image_width = width * scale;
  grid.image_height = height * scale;
  for (const auto& point : points) {
    std::vector<float> tile(std::size_t(grid.image_width) * grid.image_height, 0.5f);
    if (!point.reconstruction.empty())
      for (int y = 0; y < height * scale; ++y)
        for (int x = 0; x < width * scale; ++x) {
          const int cx = x / scale, cy = y / scale;
          const bool outline = (cx >= point.patch_x0 && cx < point.patch_x0 + point.patch_width &&
                                cy >= point.patch_y0 && cy < point.patch_y0 + point.patch_height) &&
                               (x == point.patch_x0 * scale ||
                                x == (point.patch_x0 + point.patch_width) * scale - 1 ||
                                y == point.patch_y0 * scale ||
                                y == (point.patch_y0 + point.patch_height) * scale - 1);
          tile[std::size_t(y) * grid.image_width + x] =
              outline ? 1.0f : point.reconstruction[std::size_t(cy) * width + cx];
        }
    grid.images.push_back(std::move(tile));
  }
  io::write_image_grid(path, grid, 200);
}

}  // namespace

nlohmann::json mtf_table(const CameraMtf& camera, const analysis::MtfStudyConfig& config) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto& point : camera.points) points.push_back(point_json(point));
  nlohmann::json netd = nlohmann::json::object();
  for (const auto& figure : camera.netd)
    netd[recon::decoder_name(figure.decoder)] = {
        {"centre_k", figure.centre_k}, {"edge_k", figure.edge_k}, {"draws", figure.draws}};
  nlohmann::json decoders = nlohmann::json::array();
  for (const auto kind : config.decoders) decoders.push_back(recon::decoder_name(kind));
  nlohmann::json table = {{"design", camera.design},
                          {"decoders", decoders},
                          {"cells", {camera.width, camera.height}},
                          {"noise_sigma", camera.noise_sigma},
                          {"kelvin_per_unit", camera.kelvin_per_unit},
                          {"netd_k", netd},
                          {"points", points}};
  if (camera.ideal_lens_netd_k > 0)
    table["ideal_lens"] = {{"f_number", camera.lens_f_number},
                           {"netd_k", camera.ideal_lens_netd_k}};
  return table;
}

void write_mtf_results(cli::StageContext& context, const std::string& name, const CameraMtf& camera,
                       const analysis::MtfStudyConfig& config) {
  std::string csv =
      "design,decoder,direction,angle_deg,status,mtf50_cycles_per_cell,mtf50_std_cycles_per_cell,"
      "mtf50_cycles_per_degree,degrees_per_cell,edge_contrast_k\n";
  // One panel per decoder and edge, in the order of the points.
  std::vector<io::CurvePlot> plots;
  std::vector<std::string> panel_keys;
  for (const auto& point : camera.points) {
    const auto key = recon::decoder_name(point.decoder) + "\n" + point.edge.label();
    if (std::find(panel_keys.begin(), panel_keys.end(), key) != panel_keys.end()) continue;
    panel_keys.push_back(key);
    plots.push_back(io::mtf_curve_axes(
        fmt::format("{}: MTF against incidence angle ({}, {} edge)", camera.design,
                    recon::decoder_label(point.decoder), point.edge.label())));
  }
  for (const auto& point : camera.points) {
    const bool measured = point.status == analysis::MtfStatus::measured;
    csv +=
        fmt::format("{},{},{},{:g},{},{:.4f},{:.4f},{:.4f},{:.4f},{:g}\n", camera.design,
                    recon::decoder_name(point.decoder), point.direction, point.angle_deg,
                    analysis::to_string(point.status), point.curve.mtf50, point.mtf50_std,
                    point.mtf50_cycles_per_degree(), point.degrees_per_cell, point.edge.contrast_k);
    const auto panel =
        std::size_t(std::find(panel_keys.begin(), panel_keys.end(),
                              recon::decoder_name(point.decoder) + "\n" + point.edge.label()) -
                    panel_keys.begin());
    if (measured)
      plots[panel].curves.push_back({fmt::format("{} {:g} deg", point.direction, point.angle_deg),
                                     point.curve.frequency, point.curve.mtf,
                                     point.direction == "diagonal"});
    logging::log_info(
        "{:>6} {:>7} {:>10} {:4.0f} deg: {}", recon::decoder_label(point.decoder),
        point.edge.label(), point.direction, point.angle_deg,
        measured ? fmt::format("MTF50 {:.3f} +- {:.3f} cycles/cell, {:.3f} cycles/deg",
                               point.curve.mtf50, point.mtf50_std, point.mtf50_cycles_per_degree())
                 : fmt::format("{} ({})", analysis::to_string(point.status), point.reason));
  }
  for (const auto& figure : camera.netd)
    logging::log_info(
        "{:>6} NETD (a uniform scene's reconstruction over {} draws): {:.0f} mK at the centre{}",
        recon::decoder_label(figure.decoder), figure.draws, 1e3 * figure.centre_k,
        figure.edge_k > 0 ? fmt::format(", {:.0f} mK at the side borders", 1e3 * figure.edge_k)
                          : std::string());
  const auto document = mtf_table(camera, config);
  io::write_text_atomically(context.side_output(name + ".json"), document.dump(1));
  io::write_text_atomically(context.side_output(name + ".csv"), csv);
  io::write_curve_plots(context.side_output(name + ".png").string(), plots);
  write_edge_sheet(context.side_output(name + "_edges.png").string(), camera.points,
                   config.angles_deg, camera.width, camera.height);
  const std::size_t n = std::size_t(camera.width) * std::size_t(camera.height);
  schemas::MtfArtifact artifact{document,
                                {},
                                camera.points.size(),
                                std::uint64_t(camera.width),
                                std::uint64_t(camera.height)};
  for (const auto& point : camera.points) {
    if (point.reconstruction.empty())
      artifact.reconstructions.insert(artifact.reconstructions.end(), n, 0.0f);
    else
      artifact.reconstructions.insert(artifact.reconstructions.end(), point.reconstruction.begin(),
                                      point.reconstruction.end());
  }
  schemas::write_mtf_artifact(context.output_path(context.stage().artifact).string(), artifact,
                              context.provenance());
}

}  // namespace lwir::stages
