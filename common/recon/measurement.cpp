#include "common/recon/measurement.h"

#include <fmt/format.h>

namespace lwir::recon {

NoiseConfig parse_noise_config(config::ConfigNode& node) {
  NoiseConfig config;
  // Read only when given, so that the slice of a relative-noise run stays what it was.
  if (node.has("model")) config.model = node.get_string("model", {"relative", "absolute"});
  if (config.model == "absolute") {
    node.reject_if_present("relative_sigma", "only used when noise.model is \"relative\"");
    config.absolute_sigma = node.get_number("absolute_sigma", 0.0, 1e12);
  } else {
    node.reject_if_present("absolute_sigma", "only used when noise.model is \"absolute\"");
    config.relative_sigma = node.get_number("relative_sigma", 0.0, 1.0, 0.0014);
  }
  config.seed = static_cast<std::uint64_t>(node.get_int("seed", 0, std::int64_t(1) << 62, 1));
  node.finish();
  return config;
}

double full_scale_signal(const std::vector<float>& f, std::size_t n) {
  return largest_row_sum(f, n, n);
}

std::vector<float> flat_response(const std::vector<float>& f, std::size_t n) {
  std::vector<float> flat(n);
  for (std::size_t p = 0; p < n; ++p) {
    double sum = 0;
    for (std::size_t j = 0; j < n; ++j) sum += f[p * n + j];
    flat[p] = float(sum);
  }
  return flat;
}

double noise_sigma(const NoiseConfig& noise, const std::vector<float>& f, std::size_t n) {
  return noise.sigma_for(full_scale_signal(f, n));
}

std::string NoiseConfig::describe() const {
  return model == "absolute" ? std::string("absolute, the same for every camera")
                             : fmt::format("{:g} % of full scale", 100 * relative_sigma);
}

std::vector<double> dense_product(const std::vector<float>& matrix, std::size_t n,
                                  const std::vector<double>& x) {
  std::vector<double> y(n, 0.0);
  for (std::size_t p = 0; p < n; ++p) {
    double sum = 0;
    const float* row = matrix.data() + p * n;
    for (std::size_t j = 0; j < n; ++j) sum += double(row[j]) * x[j];
    y[p] = sum;
  }
  return y;
}

}  // namespace lwir::recon
