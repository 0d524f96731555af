#pragma once
// The measurement model y = F x + noise (paper section 4.3; docs/reconstruction.md, "Noise
// model"): the `noise` section, the full-scale signal that sets sigma, and the dense product.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/config/config_node.h"

namespace lwir::recon {

// The `noise` section: sensor noise as a fraction of the full-scale signal, the largest sensor
// value of a uniform scene of radiance 1 (docs/reconstruction.md).
struct NoiseConfig {
  double relative_sigma = 0.0014;  // the paper's 0.14 %
  std::uint64_t seed = 1;
};
NoiseConfig parse_noise_config(config::ConfigNode& node);

// The largest row sum of a row-major rows x columns matrix: F's response to a uniform scene.
template <class Real>
double largest_row_sum(const std::vector<Real>& values, std::size_t rows, std::size_t columns) {
  double best = 0;
  for (std::size_t p = 0; p < rows; ++p) {
    double sum = 0;
    for (std::size_t j = 0; j < columns; ++j) sum += values[p * columns + j];
    best = std::max(best, sum);
  }
  return best;
}

// Full-scale signal of a float F [n][n] row-major, as stored in F.h5: max over sensor cells of
// F times a scene of all ones.
double full_scale_signal(const std::vector<float>& f, std::size_t n);
// The sensor noise sigma of a camera: relative_sigma of its full-scale signal.
double noise_sigma(const NoiseConfig& noise, const std::vector<float>& f, std::size_t n);
// y = M x for a float M [n][n] row-major (F or F*), accumulated in double.
std::vector<double> dense_product(const std::vector<float>& matrix, std::size_t n,
                                  const std::vector<double>& x);

}  // namespace lwir::recon
