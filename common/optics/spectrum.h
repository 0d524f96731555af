#pragma once
// The `spectrum` config section and the spectral weights of the imaging matrix (physics notes
// section 5; paper section 4.4): Gauss-Legendre nodes over the band, each weighted by the sensor's
// spectral response times the blackbody radiance of the scene, in energy units (a bolometer is a
// thermal detector), normalised to sum to one.
#include <vector>

#include "common/config/config_node.h"

namespace lwir::optics {

struct SpectrumConfig {
  double wavelength_min_um = 8;
  double wavelength_max_um = 14;
  int nodes = 5;
  double scene_temperature_k = 309;
  // Response: a table when given, else the quarter-wave cavity absorber model.
  std::vector<double> response_wavelengths_um;
  std::vector<double> response_values;
  double cavity_depth_um = 2.5;
  double cavity_conductance = 1.0;  // g, the absorber's sheet conductance in free-space units
};

SpectrumConfig parse_spectrum_config(config::ConfigNode& node);

// Planck spectral radiance in energy units, W / (m^2 sr um), at wavelength (um), temperature (K).
double planck_radiance(double wavelength_um, double temperature_k);
// Quarter-wave cavity absorptance A = 4g / ((1 + g)^2 + cot^2(2 pi d / lambda)).
double cavity_absorptance(double wavelength_um, double depth_um, double conductance);
// The configured response at a wavelength (table: linear interpolation, clamped).
double sensor_response(const SpectrumConfig& config, double wavelength_um);

struct GaussLegendre {
  std::vector<double> nodes;    // in [-1, 1], ascending
  std::vector<double> weights;  // sum to 2
};
GaussLegendre gauss_legendre(int count);

struct SpectralNodes {
  std::vector<double> wavelengths_um;
  std::vector<double> weights;  // sum to 1
};
SpectralNodes spectral_nodes(const SpectrumConfig& config);

}  // namespace lwir::optics
