#include "common/optics/spectrum.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/core/errors.h"

namespace lwir::optics {

SpectrumConfig parse_spectrum_config(config::ConfigNode& node) {
  SpectrumConfig config;
  config.wavelength_min_um = node.get_number("wavelength_min_um", 0.1, 1000, 8);
  config.wavelength_max_um = node.get_number("wavelength_max_um", 0.1, 1000, 14);
  if (config.wavelength_max_um <= config.wavelength_min_um)
    node.fail("wavelength_max_um", fmt::format("{} must exceed wavelength_min_um ({})",
                                               config.wavelength_max_um, config.wavelength_min_um));
  config.nodes = static_cast<int>(node.get_int("nodes", 1, 64, 5));
  config.scene_temperature_k = node.get_number("scene_temperature_k", 1, 10000, 309);
  if (node.has("response_wavelengths_um") || node.has("response_values")) {
    config.response_wavelengths_um =
        node.get_number_array("response_wavelengths_um", 0.1, 1000, 2, 10000);
    config.response_values = node.get_number_array("response_values", 0, 1e6, 2, 10000);
    if (config.response_values.size() != config.response_wavelengths_um.size())
      node.fail("response_values",
                fmt::format("has {} entries but response_wavelengths_um has {}",
                            config.response_values.size(), config.response_wavelengths_um.size()));
    if (!std::is_sorted(config.response_wavelengths_um.begin(),
                        config.response_wavelengths_um.end()) ||
        std::adjacent_find(config.response_wavelengths_um.begin(),
                           config.response_wavelengths_um.end()) !=
            config.response_wavelengths_um.end())
      node.fail("response_wavelengths_um", "must be strictly increasing");
    node.reject_if_present("cavity_depth_um", "not used with a response table");
    node.reject_if_present("cavity_conductance", "not used with a response table");
  } else {
    config.cavity_depth_um = node.get_number("cavity_depth_um", 0.01, 100, 2.5);
    config.cavity_conductance = node.get_number("cavity_conductance", 0.001, 1000, 1.0);
  }
  node.finish();
  return config;
}

double planck_radiance(double wavelength_um, double temperature_k) {
  constexpr double h = 6.62607015e-34, c = 299792458.0, k = 1.380649e-23;
  const double lambda = wavelength_um * 1e-6;
  const double per_metre =
      2 * h * c * c / std::pow(lambda, 5) / std::expm1(h * c / (lambda * k * temperature_k));
  return per_metre * 1e-6;  // per um
}

double cavity_absorptance(double wavelength_um, double depth_um, double conductance) {
  const double phase = 2 * std::numbers::pi * depth_um / wavelength_um;
  const double cotangent = std::cos(phase) / std::sin(phase);
  return 4 * conductance / ((1 + conductance) * (1 + conductance) + cotangent * cotangent);
}

double sensor_response(const SpectrumConfig& config, double wavelength_um) {
  if (config.response_wavelengths_um.empty())
    return cavity_absorptance(wavelength_um, config.cavity_depth_um, config.cavity_conductance);
  const auto& x = config.response_wavelengths_um;
  const auto& y = config.response_values;
  if (wavelength_um <= x.front()) return y.front();
  if (wavelength_um >= x.back()) return y.back();
  const auto upper = std::upper_bound(x.begin(), x.end(), wavelength_um) - x.begin();
  const double t = (wavelength_um - x[upper - 1]) / (x[upper] - x[upper - 1]);
  return y[upper - 1] + t * (y[upper] - y[upper - 1]);
}

GaussLegendre gauss_legendre(int count) {
  if (count < 1) throw InternalError("gauss_legendre: need at least one node");
  GaussLegendre rule;
  rule.nodes.resize(count);
  rule.weights.resize(count);
  for (int i = 0; i < count; ++i) {
    // Newton's method on P_n from the Chebyshev-like initial guess.
    double x = std::cos(std::numbers::pi * (i + 0.75) / (count + 0.5));
    double derivative = 0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1, p1 = x;
      for (int n = 2; n <= count; ++n) {
        const double p2 = ((2 * n - 1) * x * p1 - (n - 1) * p0) / n;
        p0 = p1;
        p1 = p2;
      }
      const double pn = count == 1 ? x : p1;
      const double pn_minus_1 = count == 1 ? 1 : p0;
      derivative = count * (x * pn - pn_minus_1) / (x * x - 1);
      const double step = pn / derivative;
      x -= step;
      if (std::abs(step) < 1e-15) break;
    }
    rule.nodes[count - 1 - i] = x;
    rule.weights[count - 1 - i] = 2 / ((1 - x * x) * derivative * derivative);
  }
  return rule;
}

SpectralNodes spectral_nodes(const SpectrumConfig& config) {
  const auto rule = gauss_legendre(config.nodes);
  const double middle = 0.5 * (config.wavelength_min_um + config.wavelength_max_um);
  const double half = 0.5 * (config.wavelength_max_um - config.wavelength_min_um);
  SpectralNodes spectral;
  double total = 0;
  for (int i = 0; i < config.nodes; ++i) {
    const double lambda = middle + half * rule.nodes[i];
    const double weight = rule.weights[i] * half * sensor_response(config, lambda) *
                          planck_radiance(lambda, config.scene_temperature_k);
    spectral.wavelengths_um.push_back(lambda);
    spectral.weights.push_back(weight);
    total += weight;
  }
  if (!(total > 0)) throw RuntimeError("spectral weights sum to zero");
  for (auto& weight : spectral.weights) weight /= total;
  return spectral;
}

}  // namespace lwir::optics
