#include "common/recon/cw_ssim.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "common/core/errors.h"
#include "common/fft/fft.h"

namespace lwir::recon {

namespace {

using Complex = std::complex<double>;

// Frequency (cycles/pixel, signed) of index k of an n-point DFT.
double frequency_of(int k, int n) {
  return (k <= n / 2 ? k : k - n) / double(n);
}

// Subbands of one image: [scale * orientations + orientation][height][width].
std::vector<std::vector<Complex>> steerable_subbands(const std::vector<double>& image, int width,
                                                     int height, const CwSsimOptions& options) {
  const std::size_t n = std::size_t(width) * height;
  const fft::ComplexFft2d<double> transform(height, width, 1);
  std::vector<Complex> spectrum(image.begin(), image.end());
  transform.forward(spectrum.data(), spectrum.data());
  const double pi = std::numbers::pi;
  std::vector<std::vector<Complex>> subbands;
  for (int scale = 0; scale < options.scales; ++scale) {
    // Octave band centred at 0.25 / 2^scale cycles/pixel: cos of the log2 distance, one octave
    // to either side.
    const double centre = 0.25 / std::pow(2.0, scale);
    for (int orientation = 0; orientation < options.orientations; ++orientation) {
      const double theta = pi * orientation / options.orientations;
      std::vector<Complex> band(n);
      for (int v = 0; v < height; ++v)
        for (int u = 0; u < width; ++u) {
          const double fx = frequency_of(u, width), fy = frequency_of(v, height);
          const double radius = std::hypot(fx, fy);
          const std::size_t index = std::size_t(v) * width + u;
          if (radius == 0) continue;
          const double octaves = std::log2(radius / centre);
          if (std::abs(octaves) >= 1) continue;
          const double radial = std::cos(0.5 * pi * octaves);
          double angle = std::atan2(fy, fx) - theta;
          angle = std::remainder(angle, 2 * pi);
          if (std::abs(angle) >= 0.5 * pi) continue;  // one-sided: analytic subband
          const double angular = std::pow(std::cos(angle), options.orientations - 1);
          band[index] = spectrum[index] * (radial * angular);
        }
      transform.inverse(band.data(), band.data());
      for (auto& value : band) value /= double(n);
      subbands.push_back(std::move(band));
    }
  }
  return subbands;
}

}  // namespace

double cw_ssim(const std::vector<double>& first, const std::vector<double>& second, int width,
               int height, const CwSsimOptions& options) {
  const std::size_t n = std::size_t(width) * height;
  if (first.size() != n || second.size() != n)
    throw InternalError("cw_ssim: images of different sizes");
  if (width < options.window || height < options.window)
    throw InternalError("cw_ssim: image smaller than the window");
  const auto bands1 = steerable_subbands(first, width, height, options);
  const auto bands2 = steerable_subbands(second, width, height, options);
  double total = 0;
  int count = 0;
  const int w = options.window;
  for (std::size_t b = 0; b < bands1.size(); ++b) {
    const auto& c1 = bands1[b];
    const auto& c2 = bands2[b];
    double energy = 0;
    for (std::size_t k = 0; k < n; ++k) energy += std::norm(c1[k]) + std::norm(c2[k]);
    const double stabiliser = options.stabiliser * energy / double(n) * w * w + 1e-300;
    double band_total = 0;
    int positions = 0;
    for (int y = 0; y + w <= height; ++y)
      for (int x = 0; x + w <= width; ++x) {
        Complex cross = 0;
        double power = 0;
        for (int dy = 0; dy < w; ++dy)
          for (int dx = 0; dx < w; ++dx) {
            const std::size_t k = std::size_t(y + dy) * width + std::size_t(x + dx);
            cross += c1[k] * std::conj(c2[k]);
            power += std::norm(c1[k]) + std::norm(c2[k]);
          }
        band_total += (2 * std::abs(cross) + stabiliser) / (power + stabiliser);
        ++positions;
      }
    total += band_total / positions;
    ++count;
  }
  return total / count;
}

CwSsimOptions cw_ssim_options_for(int width, int height) {
  CwSsimOptions options;
  options.window = std::min(options.window, std::min(width, height) / 3);
  return options;
}

}  // namespace lwir::recon
