#include "common/recon/temperature_scores.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lwir::recon {

TemperatureMap::TemperatureMap(const optics::SceneKelvin& scene,
                               const optics::SpectrumConfig& spectrum, double min_value,
                               double max_value, int nodes)
    : min_value_(min_value), step_((max_value - min_value) / (nodes - 1)) {
  if (!(max_value > min_value) || nodes < 2)
    throw std::invalid_argument("TemperatureMap: an empty range of scene values");
  kelvin_.reserve(std::size_t(nodes));
  for (int k = 0; k < nodes; ++k)
    kelvin_.push_back(scene.temperature_of(spectrum, min_value + k * step_));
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
    throw std::invalid_argument("score_temperature: images of different sizes");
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

}  // namespace lwir::recon
