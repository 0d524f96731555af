#include "common/analysis/mtf_study.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "common/core/errors.h"
#include "common/optics/radiometry.h"
#include "common/recon/reconstructor.h"
#include "common/recon/tikhonov.h"

namespace lwir::analysis {

std::vector<std::string> parse_azimuths(config::ConfigNode& node, const std::string& key) {
  auto directions = node.get_string_array(key, 1, 2);
  for (const auto& direction : directions)
    if (direction != "horizontal" && direction != "diagonal")
      node.fail(key, fmt::format("\"{}\" is not one of horizontal, diagonal", direction));
  return directions;
}

MtfStudyConfig parse_mtf_config(config::ConfigNode& node) {
  MtfStudyConfig config;
  if (node.has("angles_deg")) config.angles_deg = node.get_number_array("angles_deg", 0, 80, 1, 64);
  if (node.has("directions")) config.directions = parse_azimuths(node, "directions");
  config.edge_angle_deg = node.get_number("edge_angle_deg", 2, 20, 5);
  config.patch_rows = int(node.get_int("patch_rows", 8, 1024, 16));
  config.patch_half_width = int(node.get_int("patch_half_width", 4, 512, 6));
  config.min_side_cells = int(node.get_int("min_side_cells", 2, 512, 3));

  if (config.min_side_cells > config.patch_half_width)
    node.fail("min_side_cells", fmt::format("{} exceeds patch_half_width {}", config.min_side_cells,
                                            config.patch_half_width));
  config.target_width_cells = int(node.get_int("target_width_cells", 2, 4096, 12));
  // The far edge must stay out of the patch: half the patch, the edge's tilt over half the rows,
  // the rounding of the centre to a column and a cell of blur.
  const int nearest_far_edge =
      config.patch_half_width + 2 +
      int(std::ceil(std::tan(config.edge_angle_deg * std::numbers::pi / 180) * config.patch_rows /
                    2));
  if (config.target_width_cells < nearest_far_edge)
    node.fail("target_width_cells",
              fmt::format("{} puts the rectangle's far edge inside the patch (needs >= {} for "
                          "patch_half_width {}, patch_rows {}, edge_angle_deg {:g})",
                          config.target_width_cells, nearest_far_edge, config.patch_half_width,
                          config.patch_rows, config.edge_angle_deg));
  config.target_margin_cells = int(node.get_int("target_margin_cells", 0, 4096, 4));
  config.cold_level = node.get_number("cold_level", 0, 1, 0.2);
  config.hot_level = node.get_number("hot_level", 0, 1, 0.8);
  if (config.hot_level <= config.cold_level)
    node.fail("hot_level", "must exceed cold_level (the edge needs contrast)");
  config.kelvin_edges_given = node.has("edge_contrasts_k") || node.has("edge_background_k");
  config.scene_levels_given = node.has("cold_level") || node.has("hot_level");
  if (node.has("edge_contrasts_k")) {
    config.edge_contrasts_k = node.get_number_array("edge_contrasts_k", 0.01, 200, 1, 8);
    if (node.has("cold_level") || node.has("hot_level"))
      node.fail("edge_contrasts_k",
                "give the edge in kelvin or in scene levels (cold_level, hot_level), not both");
  }
  config.edge_background_k = node.get_number("edge_background_k", 100, 1000, 293);
  config.repeats = int(node.get_int("repeats", 1, 1000, 8));
  if (node.has("decoders")) {
    config.decoders.clear();
    for (const auto& name : node.get_string_array("decoders", 1, 3)) {
      const auto kind = value_named(name, recon::kDecoderKindNames);
      if (!kind || *kind == recon::DecoderKind::ura_decoder)
        node.fail("decoders", fmt::format("\"{}\" is not one of ustar, fstar, direct", name));
      if (std::find(config.decoders.begin(), config.decoders.end(), *kind) != config.decoders.end())
        node.fail("decoders", fmt::format("\"{}\" is listed twice", name));
      config.decoders.push_back(*kind);
    }
  }
  if (node.has("psf_radius_cells"))
    config.psf_radius_cells = int(node.get_int("psf_radius_cells", 1, 1024));
  if (node.has("psf_grid")) config.psf_grid = int(node.get_int("psf_grid", 1, 16));
  node.finish();
  return config;
}

std::string MtfEdge::label() const {
  return contrast_k > 0 ? fmt::format("{:g} K", contrast_k)
                        : fmt::format("scene {:g}-{:g}", cold_level, hot_level);
}

bool uses_kelvin_edges(const MtfStudyConfig& config, const recon::NoiseConfig& noise) {
  return config.kelvin_edges_given ||
         (noise.model == recon::NoiseModel::netd && !config.scene_levels_given);
}

std::vector<MtfEdge> mtf_edges(const MtfStudyConfig& config, const recon::NoiseConfig& noise,
                               const optics::SpectrumConfig& spectrum) {
  if (!uses_kelvin_edges(config, noise)) return {{0, 0, config.cold_level, config.hot_level}};
  auto contrasts = config.edge_contrasts_k;
  if (contrasts.empty()) contrasts = {5, 1};
  std::vector<MtfEdge> edges;
  for (double contrast : contrasts) {
    MtfEdge edge{contrast, config.edge_background_k, 0, 0};
    edge.cold_level = noise.scene.value_of(spectrum, config.edge_background_k);
    edge.hot_level = noise.scene.value_of(spectrum, config.edge_background_k + contrast);
    edges.push_back(edge);
  }
  return edges;
}

MtfStudyConfig with_edge(MtfStudyConfig config, const MtfEdge& edge) {
  config.cold_level = edge.cold_level;
  config.hot_level = edge.hot_level;
  return config;
}

std::string to_string(MtfStatus status) {
  switch (status) {
    case MtfStatus::measured:
      return "measured";
    case MtfStatus::outside_field_of_view:
      return "outside field of view";
    case MtfStatus::no_edge:
      return "no edge";
    case MtfStatus::no_mtf50:
      return "no MTF50";
  }
  return "?";
}

std::vector<double> slanted_square_scene(int width, int height, double centre_x, double centre_y,
                                         const MtfStudyConfig& config) {
  const double slope = std::tan(config.edge_angle_deg * std::numbers::pi / 180);
  const double half = 0.5 * config.patch_rows + config.target_margin_cells;
  constexpr int samples = 8;
  std::vector<double> scene(std::size_t(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      int inside = 0;
      for (int sy = 0; sy < samples; ++sy)
        for (int sx = 0; sx < samples; ++sx) {
          const double px = x - 0.5 + (sx + 0.5) / samples;
          const double py = y - 0.5 + (sy + 0.5) / samples;
          const double edge = centre_x + slope * (py - centre_y);  // the measured edge
          inside +=
              px >= edge && px < edge + config.target_width_cells && std::abs(py - centre_y) < half;
        }
      const double fraction = double(inside) / (samples * samples);
      scene[std::size_t(y) * width + x] =
          config.cold_level + (config.hot_level - config.cold_level) * fraction;
    }
  return scene;
}

namespace {

// Angle in degrees between the directions of tangents (tx0, ty) and (tx1, ty).
double angle_between_deg(double tx0, double tx1, double ty) {
  const double dot = tx0 * tx1 + ty * ty + 1;
  const double norm0 = std::sqrt(tx0 * tx0 + ty * ty + 1),
               norm1 = std::sqrt(tx1 * tx1 + ty * ty + 1);
  return std::acos(std::clamp(dot / (norm0 * norm1), -1.0, 1.0)) * 180 / std::numbers::pi;
}

double mean_of(const std::vector<double>& values) {
  double sum = 0;
  for (double value : values) sum += value;
  return values.empty() ? 0 : sum / double(values.size());
}

}  // namespace

MtfPoint locate_mtf_point(int w, int h, double tangent_step_x, double tangent_step_y,
                          double angle_deg, const std::string& direction,
                          const MtfStudyConfig& config) {
  MtfPoint point;
  point.angle_deg = angle_deg;
  point.direction = direction;
  const bool diagonal = direction == "diagonal";
  // The edge centre: polar angle `angle`, azimuth 0 (horizontal) or 45 degrees (diagonal).
  const double tangent = std::tan(point.angle_deg * std::numbers::pi / 180);
  const double tx = diagonal ? tangent / std::sqrt(2.0) : tangent;
  const double ty = diagonal ? tangent / std::sqrt(2.0) : 0.0;
  point.centre_x = 0.5 * (w - 1) + tx / tangent_step_x;
  point.centre_y = 0.5 * (h - 1) + ty / tangent_step_y;
  point.degrees_per_cell =
      angle_between_deg(tx - 0.5 * tangent_step_x, tx + 0.5 * tangent_step_x, ty);
  // Patch: patch_rows rows around the centre, patch_half_width cells each side of the edge,
  // clipped to the direction grid; too few cells left on a side = outside the field of view.
  const int column = int(std::lround(point.centre_x));
  const int y0 = int(std::lround(point.centre_y - 0.5 * config.patch_rows));
  const int x0 = std::max(0, column - config.patch_half_width);
  const int x1 = std::min(w - 1, column + config.patch_half_width);
  if (y0 < 0 || y0 + config.patch_rows > h || column - x0 < config.min_side_cells ||
      x1 - column < config.min_side_cells || x1 - x0 + 1 < 8) {  // the method needs 8
    point.reason = fmt::format(
        "edge at cell ({:.1f}, {:.1f}) of {}x{}: the {}x{} patch does not fit", point.centre_x,
        point.centre_y, w, h, 2 * config.patch_half_width + 1, config.patch_rows);
    return point;
  }
  point.patch_x0 = x0;
  point.patch_y0 = y0;
  point.patch_width = x1 - x0 + 1;
  point.patch_height = config.patch_rows;
  return point;
}

void measure_mtf_point(const MtfCamera& camera, std::uint64_t noise_stream,
                       const MtfStudyConfig& config, MtfPoint& point) {
  const int w = camera.measurement.width(), h = camera.measurement.height();
  const std::size_t n = std::size_t(w) * h;
  const int patch_width = point.patch_width, x0 = point.patch_x0, y0 = point.patch_y0;
  const auto scene = slanted_square_scene(w, h, point.centre_x, point.centre_y, config);
  const auto clean_sensor = camera.measurement.noiseless(scene);
  std::vector<float> sensor(n), decoded(n);
  std::vector<MtfCurve> curves;
  std::vector<double> mtf50s;
  for (int r = 0; r < config.repeats; ++r) {
    auto noisy = clean_sensor;
    camera.measurement.add_noise(noisy.data(), noise_stream + std::uint64_t(r));
    for (std::size_t p = 0; p < n; ++p) sensor[p] = float(noisy[p]);
    camera.decoder->apply(sensor.data(), decoded.data(), 1);
    if (r == 0) point.reconstruction = decoded;
    std::vector<double> patch(std::size_t(patch_width) * config.patch_rows);
    for (int y = 0; y < config.patch_rows; ++y)
      for (int x = 0; x < patch_width; ++x)
        patch[std::size_t(y) * patch_width + x] =
            decoded[std::size_t(y0 + y) * w + std::size_t(x0 + x)];
    try {
      curves.push_back(slanted_edge_mtf(patch, patch_width, config.patch_rows));
      mtf50s.push_back(curves.back().mtf50);
    } catch (const NoEdgeFound& error) {
      point.status = MtfStatus::no_edge;
      point.reason = fmt::format("noise draw {} of {}: {}", r + 1, config.repeats, error.what());
      return;
    }
  }
  point.status = MtfStatus::measured;
  point.curve = curves.front();
  for (const auto& curve : curves)  // one patch size: one frequency grid
    if (curve.frequency != point.curve.frequency)
      throw InternalError("measure_mtf_point: noise draws on different frequency grids");
  for (std::size_t k = 0; k < point.curve.mtf.size(); ++k) {
    double sum = 0;
    for (const auto& curve : curves) sum += curve.mtf[k];
    point.curve.mtf[k] = sum / double(curves.size());
  }
  point.curve.mtf50 = mtf_crossing(point.curve.frequency, point.curve.mtf, 0.5);
  if (point.curve.mtf50 <= 0) {
    point.status = MtfStatus::no_mtf50;
    point.reason = fmt::format(
        "the mean of {} draws does not cross 0.5 (from {:.2f} to {:.2f}): "
        "the edge is below the noise",
        curves.size(), point.curve.mtf.front(), point.curve.mtf.back());
  }
  double variance = 0;
  const double mean = mean_of(mtf50s);
  for (double value : mtf50s) variance += (value - mean) * (value - mean);
  point.mtf50_std = mtf50s.size() > 1 ? std::sqrt(variance / double(mtf50s.size() - 1)) : 0;
}

std::uint64_t mtf_noise_stream(std::uint64_t seed, std::size_t direction, std::size_t angle) {
  return seed + 1'000'003ull * (direction + 1) + 10'007ull * angle;
}

std::vector<MtfPoint> mtf_against_angle(const MtfCamera& camera, const MtfStudyConfig& config) {
  const int w = camera.measurement.width(), h = camera.measurement.height();
  std::vector<MtfPoint> points;
  for (std::size_t d = 0; d < config.directions.size(); ++d)
    for (std::size_t a = 0; a < config.angles_deg.size(); ++a) {
      auto point = locate_mtf_point(w, h, camera.tangent_step_x, camera.tangent_step_y,
                                    config.angles_deg[a], config.directions[d], config);
      if (point.patch_width > 0)
        measure_mtf_point(camera, mtf_noise_stream(camera.measurement.seed(), d, a), config, point);
      points.push_back(std::move(point));
    }
  return points;
}

}  // namespace lwir::analysis
