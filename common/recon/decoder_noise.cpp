#include "common/recon/decoder_noise.h"

#include <fmt/format.h>

#include <cmath>

namespace lwir::recon {
namespace {

// The cells of a 3 x 3 block centred at (cx, cy), clamped into the grid.
std::vector<std::size_t> block(int width, int height, int cx, int cy) {
  std::vector<std::size_t> cells;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = std::clamp(cx + dx, 0, width - 1), y = std::clamp(cy + dy, 0, height - 1);
      cells.push_back(std::size_t(y) * std::size_t(width) + std::size_t(x));
    }
  return cells;
}

}  // namespace

DecoderNoise decoder_noise(const Reconstructor& decoder, int width, int height, double sigma,
                           int draws, std::uint64_t stream) {
  const std::size_t n = std::size_t(width) * std::size_t(height);
  const auto centre = block(width, height, width / 2, height / 2);
  auto edge = block(width, height, 1, height / 2);
  const auto right = block(width, height, width - 2, height / 2);
  edge.insert(edge.end(), right.begin(), right.end());
  const int batch = decoder.batch();
  std::vector<float> sensor(std::size_t(batch) * n), scene(std::size_t(batch) * n);
  double centre_sum = 0, edge_sum = 0;
  for (int first = 0; first < draws; first += batch) {
    const int count = std::min(batch, draws - first);
    std::fill(sensor.begin(), sensor.end(), 0.0f);
    for (int k = 0; k < count; ++k)
      add_gaussian_noise(sensor.data() + std::size_t(k) * n, n, sigma,
                         stream + std::uint64_t(first + k));
    decoder.apply(sensor.data(), scene.data(), count);
    for (int k = 0; k < count; ++k) {
      const float* x = scene.data() + std::size_t(k) * n;
      for (auto cell : centre) centre_sum += double(x[cell]) * x[cell];
      for (auto cell : edge) edge_sum += double(x[cell]) * x[cell];
    }
  }
  return {std::sqrt(centre_sum / (double(draws) * double(centre.size()))),
          std::sqrt(edge_sum / (double(draws) * double(edge.size()))), draws};
}

CameraNoiseReport camera_noise_report(const NoiseConfig& resolved_noise, double sigma,
                                      const std::vector<float>& flat_response, int width,
                                      int height, const optics::SpectrumConfig& spectrum) {
  CameraNoiseReport report;
  report.sigma = sigma;
  const std::size_t row = std::size_t(height / 2) * std::size_t(width);
  report.raw_centre = sigma / flat_response[row + std::size_t(width / 2)];
  report.raw_edge = sigma / (0.5 * (flat_response[row] + flat_response[row + width - 1]));
  report.noise = resolved_noise.to_json();
  report.scene = resolved_noise.scene;
  report.kelvin_per_unit = resolved_noise.scene.kelvin_per_unit(spectrum, 0.0);
  if (resolved_noise.model == NoiseModel::netd) {
    const auto& chain = resolved_noise.sensor_noise;
    const double binning = chain.cell_sigma_w / chain.pixel_sigma_w;
    report.lens_netd_k = 1e-3 * resolved_noise.sensor.netd_mk * chain.frame_sigma_w /
                         (binning * binning * chain.pixel_sigma_w);
    report.lens_label = fmt::format(
        "an ideal f/{:g} lens camera (transmission {:g}) on the same "
        "{:g} x {:g}-pixel cells",
        resolved_noise.sensor.f_number, resolved_noise.sensor.optics_transmission, binning,
        binning);
  }
  return report;
}

nlohmann::json CameraNoiseReport::to_json() const {
  nlohmann::json decoders_json = nlohmann::json::object();
  for (const auto& [name, figures] : decoders)
    decoders_json[name] = {
        {"centre", figures.centre}, {"edge", figures.edge}, {"draws", figures.draws}};
  nlohmann::json record = {{"sigma", sigma},
                           {"raw_centre", raw_centre},
                           {"raw_edge", raw_edge},
                           {"decoders", decoders_json},
                           {"units", "scene units (1 = the scene's range)"}};
  if (kelvin_per_unit > 0) {
    record["kelvin_per_unit"] = kelvin_per_unit;
    record["scene_k"] = {{"zero_k", scene.zero_k}, {"one_k", scene.one_k}};
  }
  if (lens_netd_k > 0) {
    record["lens_netd_k"] = lens_netd_k;
    record["lens"] = lens_label;
  }
  record["noise"] = noise;
  if (!temperature_maps.empty()) record["temperature_maps"] = temperature_maps;
  return record;
}

std::vector<std::string> CameraNoiseReport::lines() const {
  auto figure = [&](double centre, double edge) {
    std::string text = fmt::format("{:.4g} / {:.4g} scene units", centre, edge);
    if (kelvin_per_unit > 0)
      text += fmt::format(" = {:.0f} / {:.0f} mK", 1e3 * centre * kelvin_per_unit,
                          1e3 * edge * kelvin_per_unit);
    return text;
  };
  std::vector<std::string> out;
  out.push_back(
      fmt::format("raw frame (sigma {:.4g}; NETD, the uniform step that moves a cell by "
                  "one sigma, centre / edge): {}",
                  sigma, figure(raw_centre, raw_edge)));
  for (const auto& [name, figures] : decoders)
    out.push_back(fmt::format("{} (std over {} noise draws, centre / edge): {}", name,
                              figures.draws, figure(figures.centre, figures.edge)));
  if (lens_netd_k > 0)
    out.push_back(fmt::format("beside it, {}: NETD {:.1f} mK", lens_label, 1e3 * lens_netd_k));
  return out;
}

}  // namespace lwir::recon
