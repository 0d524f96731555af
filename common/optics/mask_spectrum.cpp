#include "common/optics/mask_spectrum.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/core/errors.h"
#include "common/fft/fft.h"

namespace lwir::optics {
namespace {

constexpr double kPi = std::numbers::pi;

double sinc(double x) {
  return x == 0 ? 1.0 : std::sin(kPi * x) / (kPi * x);
}

// A raster pixel's own transform p sinc(p g) (square pixels) with the phase of pixel 0's centre,
// exp(-i 2 pi g x_first) (a lateral offset of the mask is a phase ramp on its coefficients, exact
// for the periodic mask): x for kx in [kx_first, kx_max], y (with 1 / (Px Py)) for |ky| <= ky_max.
struct PixelFactors {
  std::vector<std::complex<double>> x, y;
};
PixelFactors pixel_factors(const MaskRaster& raster, double period_x_um, double period_y_um,
                           int kx_first, int kx_max, int ky_max, double offset_x_um,
                           double offset_y_um) {
  const double p = raster.pitch_um;
  const double x_first = -0.5 * raster.width_px * p + 0.5 * p + offset_x_um;
  const double y_first = -0.5 * raster.height_px * p + 0.5 * p + offset_y_um;
  PixelFactors factors;
  for (int kx = kx_first; kx <= kx_max; ++kx) {
    const double g = kx / period_x_um;
    factors.x.push_back(std::polar(p * sinc(p * g), -2 * kPi * g * x_first));
  }
  for (int ky = -ky_max; ky <= ky_max; ++ky) {
    const double g = ky / period_y_um;
    factors.y.push_back(
        std::polar(p * sinc(p * g) / (period_x_um * period_y_um), -2 * kPi * g * y_first));
  }
  return factors;
}

}  // namespace

void MaskSpectrum::check_layout(const MaskRaster& raster, double period_x_um, double period_y_um,
                                int& lx, int& ly) const {
  const double p = raster.pitch_um;
  lx = static_cast<int>(std::lround(period_x_um / p));
  ly = static_cast<int>(std::lround(period_y_um / p));
  if (std::abs(lx * p - period_x_um) > 1e-6 * p || std::abs(ly * p - period_y_um) > 1e-6 * p)
    throw InternalError("the period must be a whole number of mask raster pixels");
  if (lx < raster.width_px || ly < raster.height_px)
    throw InternalError("the period is smaller than the mask");
  if (kx_max_ > lx / 2 || ky_max_ > ly / 2)
    throw InternalError(fmt::format(
        "mask raster pitch {} um is too coarse for spatial frequencies up to {:.3g} / um", p,
        std::max(kx_max_ / period_x_um, ky_max_ / period_y_um)));
}

// The rectangle's coefficients: per axis the pixel factor p sinc(p g) exp(-i 2 pi g x_first) times
// the Dirichlet kernel sum_{x < width} exp(-i 2 pi k x / l) = exp(-i pi k (width - 1) / l)
// sin(pi k width / l) / sin(pi k / l), the transform of a raster row of ones.
void MaskSpectrum::build_aperture(const MaskRaster& raster, double period_x_um, double period_y_um,
                                  int lx, int ly, double offset_x_um, double offset_y_um) {
  const auto factors = pixel_factors(raster, period_x_um, period_y_um, -kx_max_, kx_max_, ky_max_,
                                     offset_x_um, offset_y_um);
  const auto dirichlet = [](int k, int count, int length) {
    if (k == 0) return std::complex<double>(count);
    const double angle = kPi * k / length;
    return std::polar(std::sin(angle * count) / std::sin(angle), -angle * (count - 1));
  };
  aperture_x_.resize(std::size_t(2 * kx_max_ + 1));
  for (int kx = -kx_max_; kx <= kx_max_; ++kx)
    aperture_x_[std::size_t(kx + kx_max_)] = std::complex<float>(
        factors.x[std::size_t(kx + kx_max_)] * dirichlet(kx, raster.width_px, lx));
  aperture_y_.resize(std::size_t(2 * ky_max_ + 1));
  for (int ky = -ky_max_; ky <= ky_max_; ++ky)
    aperture_y_[std::size_t(ky + ky_max_)] = std::complex<float>(
        factors.y[std::size_t(ky + ky_max_)] * dirichlet(ky, raster.height_px, ly));
}

MaskSpectrum::MaskSpectrum(const MaskRaster& raster, double period_x_um, double period_y_um,
                           int kx_max, int ky_max, double offset_x_um, double offset_y_um)
    : kx_max_(kx_max), ky_max_(ky_max), row_(std::size_t(2 * kx_max + 1)) {
  int lx = 0, ly = 0;
  check_layout(raster, period_x_um, period_y_um, lx, ly);
  build_aperture(raster, period_x_um, period_y_um, lx, ly, offset_x_um, offset_y_um);
  const int width = raster.width_px, height = raster.height_px;
  const auto [factor_x, factor_y] =
      pixel_factors(raster, period_x_um, period_y_um, 0, kx_max, ky_max, offset_x_um, offset_y_um);

  // Stage 1: each raster row, zero-padded to the period, transformed along x; keep kx >= 0.
  const std::size_t kept = std::size_t(kx_max) + 1;
  std::vector<std::complex<float>> rows(std::size_t(height) * kept);
  constexpr int kBlock = 32;
  const fft::RealFftLines<float> row_fft(lx, kBlock, lx, lx / 2 + 1);
#pragma omp parallel
  {
    std::vector<float> in(std::size_t(kBlock) * lx);
    std::vector<std::complex<float>> out(std::size_t(kBlock) * (lx / 2 + 1));
#pragma omp for schedule(dynamic)
    for (int first = 0; first < height; first += kBlock) {
      std::fill(in.begin(), in.end(), 0.0f);
      const int count = std::min(kBlock, height - first);
      for (int i = 0; i < count; ++i)
        for (int x = 0; x < width; ++x)
          in[std::size_t(i) * lx + x] =
              raster.coverage.empty()
                  ? float(raster.transmission[std::size_t(first + i) * width + x])
                  : raster.coverage[std::size_t(first + i) * width + x];
      row_fft.execute(in.data(), out.data());
      for (int i = 0; i < count; ++i)
        for (std::size_t kx = 0; kx < kept; ++kx)
          rows[std::size_t(first + i) * kept + kx] = std::complex<float>(
              std::complex<double>(out[std::size_t(i) * (lx / 2 + 1) + kx]) * factor_x[kx]);
    }
  }

  // Stage 2: each kept column, zero-padded to the period, transformed along y.
  data_.assign(row_ * std::size_t(2 * ky_max + 1), 0);
  constexpr int kColumns = 16;
  const fft::ComplexFftLines<float> column_fft(ly, kColumns, kColumns, 1, fft::Direction::forward,
                                               fft::ComplexFftLines<float>::Placement::in_place);
#pragma omp parallel
  {
    std::vector<std::complex<float>> block(std::size_t(ly) * kColumns);
#pragma omp for schedule(dynamic)
    for (int first = 0; first <= kx_max; first += kColumns) {
      std::fill(block.begin(), block.end(), 0);
      const int count = std::min(kColumns, kx_max + 1 - first);
      for (int y = 0; y < height; ++y)
        for (int c = 0; c < count; ++c)
          block[std::size_t(y) * kColumns + c] = rows[std::size_t(y) * kept + first + c];
      column_fft.execute(block.data(), block.data());
      for (int ky = -ky_max; ky <= ky_max; ++ky) {
        const int index = ky >= 0 ? ky : ly + ky;
        for (int c = 0; c < count; ++c) {
          const int kx = first + c;
          const auto value =
              std::complex<float>(std::complex<double>(block[std::size_t(index) * kColumns + c]) *
                                  factor_y[ky + ky_max]);
          data_[std::size_t(ky + ky_max) * row_ + std::size_t(kx + kx_max)] = value;
          // A real mask: c(-k) = conj(c(k)).
          data_[std::size_t(-ky + ky_max) * row_ + std::size_t(-kx + kx_max)] = std::conj(value);
        }
      }
    }
  }
}

MaskSpectrum::MaskSpectrum(const MaskRaster& raster, double lambda_um, double period_x_um,
                           double period_y_um, int kx_max, int ky_max, double offset_x_um,
                           double offset_y_um)
    : kx_max_(kx_max), ky_max_(ky_max), row_(std::size_t(2 * kx_max + 1)) {
  int lx = 0, ly = 0;
  check_layout(raster, period_x_um, period_y_um, lx, ly);
  build_aperture(raster, period_x_um, period_y_um, lx, ly, offset_x_um, offset_y_um);
  const int width = raster.width_px, height = raster.height_px;
  if (raster.thickness_um.size() != std::size_t(width) * height)
    throw InternalError("a profile mask needs a thickness for every raster pixel");
  // The same pixel factors as the real constructor, for every kx (no conjugate symmetry).
  const auto [factor_x, factor_y] = pixel_factors(raster, period_x_um, period_y_um, -kx_max, kx_max,
                                                  ky_max, offset_x_um, offset_y_um);
  // Any error of the material (a wavelength outside its table) is thrown here, not inside the
  // parallel loop, where it could not propagate.
  (void)thin_element_transmission(raster.model.material, 0, lambda_um);
  // Stage 1: each row of pixel transmissions, zero-padded to the period, transformed along x.
  const std::size_t kept = row_;
  std::vector<std::complex<float>> rows(std::size_t(height) * kept);
  const fft::ComplexFftLines<float> row_fft(lx, 1, 1, lx, fft::Direction::forward,
                                            fft::ComplexFftLines<float>::Placement::in_place);
#pragma omp parallel
  {
    std::vector<std::complex<float>> line(static_cast<std::size_t>(lx));
#pragma omp for schedule(dynamic)
    for (int y = 0; y < height; ++y) {
      std::fill(line.begin(), line.end(), 0);
      for (int x = 0; x < width; ++x) {
        const std::size_t pixel = std::size_t(y) * width + x;
        if (raster.transmission[pixel])
          line[x] = std::complex<float>(thin_element_transmission(
              raster.model.material, raster.thickness_um[pixel], lambda_um));
      }
      row_fft.execute(line.data(), line.data());
      for (int kx = -kx_max; kx <= kx_max; ++kx)
        rows[std::size_t(y) * kept + std::size_t(kx + kx_max)] =
            std::complex<float>(std::complex<double>(line[std::size_t(kx >= 0 ? kx : lx + kx)]) *
                                factor_x[kx + kx_max]);
    }
  }
  // Stage 2: each kept column, zero-padded to the period, transformed along y.
  data_.assign(row_ * std::size_t(2 * ky_max + 1), 0);
  const fft::ComplexFftLines<float> column_fft(ly, 1, 1, ly, fft::Direction::forward,
                                               fft::ComplexFftLines<float>::Placement::in_place);
#pragma omp parallel
  {
    std::vector<std::complex<float>> column(static_cast<std::size_t>(ly));
#pragma omp for schedule(dynamic)
    for (int c = 0; c < int(kept); ++c) {
      std::fill(column.begin(), column.end(), 0);
      for (int y = 0; y < height; ++y) column[y] = rows[std::size_t(y) * kept + c];
      column_fft.execute(column.data(), column.data());
      for (int ky = -ky_max; ky <= ky_max; ++ky)
        data_[std::size_t(ky + ky_max) * row_ + std::size_t(c)] =
            std::complex<float>(std::complex<double>(column[std::size_t(ky >= 0 ? ky : ly + ky)]) *
                                factor_y[ky + ky_max]);
    }
  }
}

}  // namespace lwir::optics
