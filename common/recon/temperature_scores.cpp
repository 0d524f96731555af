#include "common/recon/temperature_scores.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/config/config_node.h"
#include "common/core/errors.h"
#include "common/optics/spectrum.h"

namespace lwir::recon {

TemperatureMap::TemperatureMap(const optics::SceneKelvin& scene,
                               const optics::SpectrumConfig& spectrum, double min_value,
                               double max_value, int nodes)
    // Below the value of a 100 K scene there is no radiance to speak of (a wide scene mapping
    // puts -2 units below zero radiance): the table starts there and clamps below.
    : min_value_(std::max(min_value, scene.value_of(spectrum, 100))),
      step_((max_value - min_value_) / (nodes - 1)) {
  if (!(max_value > min_value_) || nodes < 2)
    throw InternalError("TemperatureMap: an empty range of scene values");
  kelvin_.reserve(std::size_t(nodes));
  for (int k = 0; k < nodes; ++k)
    kelvin_.push_back(scene.temperature_of(spectrum, min_value_ + k * step_));
}

double TemperatureMap::kelvin(double value) const {
  const double position = std::clamp((value - min_value_) / step_, 0.0, double(kelvin_.size() - 1));
  const auto low = std::min(std::size_t(position), kelvin_.size() - 2);
  const double t = position - double(low);
  return (1 - t) * kelvin_[low] + t * kelvin_[low + 1];
}

TemperatureScore score_temperature(const std::vector<double>& truth,
                                   const std::vector<double>& estimate, const TemperatureMap& map) {
  if (truth.size() != estimate.size() || truth.empty())
    throw InternalError("score_temperature: images of different sizes");
  double sum = 0, low = 1e300, high = -1e300;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double true_k = map.kelvin(truth[i]);
    const double error = map.kelvin(estimate[i]) - true_k;
    sum += error * error;
    low = std::min(low, true_k);
    high = std::max(high, true_k);
  }
  TemperatureScore score;
  score.rmse_k = std::sqrt(sum / double(truth.size()));
  score.range_k = high - low;
  // A perfect or a flat map has no PSNR: 0 here, and the RMS error says what happened.
  score.psnr_range_db =
      score.rmse_k > 0 && score.range_k > 0 ? 20 * std::log10(score.range_k / score.rmse_k) : 0;
  return score;
}

TemperatureScore mean_temperature_score(const std::vector<TemperatureScore>& scores) {
  TemperatureScore mean;
  for (const auto& score : scores) {
    mean.rmse_k += score.rmse_k / double(scores.size());
    mean.range_k += score.range_k / double(scores.size());
    mean.psnr_range_db += score.psnr_range_db / double(scores.size());
  }
  return mean;
}

std::string TemperatureScale::to_json() const {
  return nlohmann::json{{"zero_k", scene.zero_k}, {"one_k", scene.one_k}, {"spectrum", spectrum}}
      .dump();
}

TemperatureScale TemperatureScale::from_json(const std::string& text, const std::string& file) {
  TemperatureScale scale;
  try {
    const auto record = nlohmann::json::parse(text);
    scale.scene.zero_k = record.at("zero_k").get<double>();
    scale.scene.one_k = record.at("one_k").get<double>();
    scale.spectrum = record.at("spectrum");
  } catch (const nlohmann::json::exception& error) {
    throw RuntimeError(fmt::format("{}: its scene_kelvin attribute is not a temperature scale ({})",
                                   file, error.what()));
  }
  if (!(scale.scene.zero_k > 0 && scale.scene.one_k > scale.scene.zero_k))
    throw RuntimeError(fmt::format("{}: its scene_kelvin attribute maps 0 to {} K and 1 to {} K",
                                   file, scale.scene.zero_k, scale.scene.one_k));
  try {  // the spectrum is validated as the config's own section is
    nlohmann::json effective;
    config::ConfigNode node(scale.spectrum, "spectrum", file, effective);
    optics::parse_spectrum_config(node);
  } catch (const ConfigError& error) {
    throw RuntimeError(
        fmt::format("{}: its scene_kelvin attribute holds a spectrum that does not "
                    "validate: {}",
                    file, error.what()));
  }
  return scale;
}

TemperatureMap TemperatureScale::map() const {
  nlohmann::json effective;
  config::ConfigNode node(spectrum, "spectrum", "scene_kelvin", effective);
  return TemperatureMap(scene, optics::parse_spectrum_config(node));
}

}  // namespace lwir::recon
