#pragma once
// The measurement model y = F x + noise (paper section 4.3; docs/reconstruction.md, "Noise
// model"): the `noise` section, the full-scale signal that sets sigma, and the dense product.
#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "common/config/config_node.h"
#include "common/core/named_enum.h"
#include "common/io/artifact.h"
#include "common/recon/sensor_noise.h"

namespace lwir::recon {

// The `noise` section (docs/reconstruction.md, "Noise model"): the sensor noise sigma per cell,
//   "relative"  relative_sigma of the camera's own full-scale signal, the largest sensor value of
//               a uniform scene of radiance 1 (the paper's synthetic-KAIST recipe): a mask that
//               passes more light gets more noise;
//   "absolute"  absolute_sigma in F's units (a unit normal plane wave on one cell), the same for
//               every camera on the sensor, as for a microbolometer, whose noise does not grow
//               with the light;
//   "netd"      the sensor's own noise from its datasheet (`sensor`, recon/sensor_noise.h), in
//               F's units for the camera's radiometry and the scene's kelvin (`scene`): the
//               same watts for every camera on the sensor. Needs the camera: resolved_for().
enum class NoiseModel { relative, absolute, netd };
inline constexpr EnumNames<NoiseModel, 3> kNoiseModelNames{{{NoiseModel::relative, "relative"},
                                                            {NoiseModel::absolute, "absolute"},
                                                            {NoiseModel::netd, "netd"}}};

struct NoiseConfig {
  NoiseModel model = NoiseModel::relative;
  double relative_sigma = 0.0014;  // the paper's 0.14 %
  double absolute_sigma = 0;
  std::uint64_t seed = 1;
  SensorDatasheet sensor;     // netd
  optics::SceneKelvin scene;  // netd: what scene values 0 and 1 are in kelvin
  SensorNoise sensor_noise;   // netd, once resolved_for a camera
  bool resolved = false;

  // The noise of this config on `camera` (netd: its chain in watts and in F's units).
  NoiseConfig resolved_for(const optics::CameraRadiometry& camera) const;
  // The sigma of a camera whose full-scale signal is full_scale (netd: once resolved).
  double sigma_for(double full_scale) const;
  // How sigma was set, for logs: "0.14 % of full scale", "absolute", "NETD 50 mK at f/1 ...".
  std::string describe() const;
  // The model and its values, for artifacts' JSON records.
  nlohmann::json to_json() const;
};
NoiseConfig parse_noise_config(config::ConfigNode& node);
// The noise resolved for the camera an F artifact (F.h5, a shard) was simulated for, from its
// recorded geometry and spectrum (the relative and absolute rules need nothing: returned as is).
NoiseConfig noise_for_imaging_matrix(const NoiseConfig& noise, const io::InputArtifact& f_input);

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

// F 1 of a float F [n][n] row-major: the sensor image of a flat unit scene (the direct decoder's
// flat field), accumulated in double.
std::vector<float> flat_response(const std::vector<float>& f, std::size_t n);

// Full-scale signal of a float F [n][n] row-major, as stored in F.h5: max over sensor cells of
// F times a scene of all ones.
double full_scale_signal(const std::vector<float>& f, std::size_t n);
// The sensor noise sigma of a camera (NoiseConfig::sigma_for its full-scale signal).
double noise_sigma(const NoiseConfig& noise, const std::vector<float>& f, std::size_t n);
// The noise of output i of a linear decoder D [rows][columns] (row-major) under N(0, sigma^2)
// per input: sigma sqrt(sum_k D_ik^2).
double linear_decoder_noise(const std::vector<float>& decoder, std::size_t columns, std::size_t i,
                            double sigma);
// y = M x for a float M [n][n] row-major (F or F*), accumulated in double.
std::vector<double> dense_product(const std::vector<float>& matrix, std::size_t n,
                                  const std::vector<double>& x);

// Adds N(0, sigma) draws of the stream `stream` (mt19937_64) to y[0 .. n) in order, as Real:
// the one noise generator of every simulated measurement.
template <class Real>
void add_gaussian_noise(Real* y, std::size_t n, double sigma, std::uint64_t stream) {
  std::mt19937_64 random(stream);
  std::normal_distribution<double> normal(0.0, sigma);
  for (std::size_t p = 0; p < n; ++p) y[p] += Real(normal(random));
}

// One simulated camera, the forward model every stage that simulates measurements uses:
// y = F x + n with n ~ N(0, sigma^2) independently per sensor cell. Each measurement draws its
// noise from its own stream, an mt19937_64 seeded with a number the caller derives from the
// run's seed (so every stage's draws are reproducible and independent of the others').
// F [n][n] row-major (rows: sensor cells, columns: directions) is referenced, not copied.
class SimulatedCamera {
 public:
  SimulatedCamera() = default;
  SimulatedCamera(const std::vector<float>& f, int width, int height, double noise_sigma,
                  std::uint64_t seed = 1)
      : f_(&f), width_(width), height_(height), noise_sigma_(noise_sigma), seed_(seed) {}
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t size() const { return std::size_t(width_) * std::size_t(height_); }
  double noise_sigma() const { return noise_sigma_; }
  std::uint64_t seed() const { return seed_; }  // the run's seed, for deriving streams
  const std::vector<float>& f() const { return *f_; }

  // F x, accumulated in double.
  std::vector<double> noiseless(const std::vector<double>& x) const {
    return dense_product(*f_, size(), x);
  }
  // Adds the noise of `stream` to y[0 .. n): N(0, sigma) draws in cell order, as Real.
  template <class Real>
  void add_noise(Real* y, std::uint64_t stream) const {
    add_gaussian_noise(y, size(), noise_sigma_, stream);
  }
  // F x + the noise of `stream`.
  std::vector<double> measure(const std::vector<double>& x, std::uint64_t stream) const {
    auto y = noiseless(x);
    add_noise(y.data(), stream);
    return y;
  }

 private:
  const std::vector<float>* f_ = nullptr;
  int width_ = 0, height_ = 0;
  double noise_sigma_ = 0;
  std::uint64_t seed_ = 1;
};

}  // namespace lwir::recon
