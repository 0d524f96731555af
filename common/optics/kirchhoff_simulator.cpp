#include "common/optics/kirchhoff_simulator.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/core/errors.h"
#include "common/fft/fft.h"

namespace lwir::optics {
namespace {

constexpr double kPi = std::numbers::pi;

// The smallest integer >= n whose prime factors are 2, 3, 5 or 7 (FFTW's fast sizes).
int next_smooth(int n) {
  for (int candidate = std::max(1, n);; ++candidate) {
    int rest = candidate;
    for (int factor : {2, 3, 5, 7})
      while (rest % factor == 0) rest /= factor;
    if (rest == 1) return candidate;
  }
}

double sinc(double x) {
  return x == 0 ? 1.0 : std::sin(kPi * x) / (kPi * x);
}

}  // namespace

SimulationConfig parse_simulation_config(config::ConfigNode& node) {
  SimulationConfig config;
  config.band_limit_deg = node.get_number("band_limit_deg", 0, 89, 0);
  config.band_taper_deg = node.get_number("band_taper_deg", 0, 30, 5);
  config.max_sample_pitch_wavelengths =
      node.get_number("max_sample_pitch_wavelengths", 0.05, 1.0, 0.5);
  config.solid_angle_falloff = node.get_bool("solid_angle_falloff", true);
  config.checkpoint_interval_s = node.get_number("checkpoint_interval_s", 0, 1e6, 120);
  auto& assembly = config.assembly;
  assembly.offset_x_um = node.get_number("mask_offset_x_um", -1e4, 1e4, 0);
  assembly.offset_y_um = node.get_number("mask_offset_y_um", -1e4, 1e4, 0);
  assembly.gap_change_um = node.get_number("gap_change_um", -1e4, 1e4, 0);
  assembly.roll_deg = node.get_number("mask_roll_deg", -45, 45, 0);
  // Read only when given, so that the slices (and the artifacts) of configs without it stay.
  if (node.has("mask_roll_resampling"))
    config.mask_roll_resampling =
        parse_roll_resampling(node.get_string("mask_roll_resampling", {"nearest", "bilinear"}));
  if (node.has("direction_samples"))
    config.direction_samples = int(node.get_int("direction_samples", 1, 16, 1));
  if (node.has("calibration")) {
    auto record = node.child("calibration");
    config.as_built = parse_as_built_record(record);
  }
  node.finish();
  return config;
}

SimulationPlan plan_simulation(const CameraGeometry& geometry, const SimulationConfig& config,
                               const SpectralNodes& spectral) {
  SimulationPlan plan;
  // The assembled gap (band and period); the direction range below is the nominal camera's.
  const double z = assembled_gap_um(geometry.config(), config.assembly);
  const double cell = geometry.cell_pitch_um();
  const double sensor_w = geometry.width_cells() * cell, sensor_h = geometry.height_cells() * cell;
  const double reach_x = 0.5 * (geometry.mask_width_um() + sensor_w);
  const double reach_y = 0.5 * (geometry.mask_height_um() + sensor_h);
  // Widest axis-aligned angle from a mask edge to the opposite sensor edge (physics notes: 72 deg
  // for the paper).
  const double band_rad = config.band_limit_deg > 0 ? config.band_limit_deg * kPi / 180
                                                    : std::atan(std::max(reach_x, reach_y) / z);
  plan.band_sin = std::sin(band_rad);
  // A hard cut of the angular spectrum leaves an end-point term (a few % for small apertures,
  // tested); a raised-cosine roll-off over the last degrees removes it.
  plan.taper_start_sin = std::sin(std::max(0.0, band_rad - config.band_taper_deg * kPi / 180));
  // Period rule: periodic copies of the mask must stay out of reach of the sensor for every
  // propagated angle: P >= (W_mask + W_sensor) / 2 + z tan(phi_max).
  const double reach = z * std::tan(band_rad);
  plan.period_cells_x = next_smooth(static_cast<int>(std::ceil((reach_x + reach) / cell)));
  plan.period_cells_y = next_smooth(static_cast<int>(std::ceil((reach_y + reach) / cell)));
  plan.period_x_um = plan.period_cells_x * cell;
  plan.period_y_um = plan.period_cells_y * cell;
  plan.wavelengths_um = spectral.wavelengths_um;
  plan.weights = spectral.weights;
  const double pitch = geometry.config().pixel_pitch_um;
  for (double lambda : plan.wavelengths_um)
    plan.samples_per_pixel.push_back(
        static_cast<int>(std::ceil(pitch / (config.max_sample_pitch_wavelengths * lambda) - 1e-9)));
  plan.direction_samples = config.direction_samples;
  plan.direction_step_tan_x = geometry.direction_tangent_x(1) - geometry.direction_tangent_x(0);
  plan.direction_step_tan_y = geometry.direction_tangent_y(1) - geometry.direction_tangent_y(0);
  // The sub-directions of the outermost cells reach (s - 1) / 2s of a step beyond their centres.
  const double spread = config.direction_samples > 1
                            ? 0.5 * (config.direction_samples - 1) / config.direction_samples
                            : 0.0;
  // |u_x| = |t_x| / sqrt(1 + t_x^2 + t_y^2) is largest at the widest t_x and t_y = 0.
  const double tx = std::max(std::abs(geometry.direction_tangent_x(0)),
                             std::abs(geometry.direction_tangent_x(geometry.width_cells() - 1))) +
                    spread * std::abs(plan.direction_step_tan_x);
  const double ty = std::max(std::abs(geometry.direction_tangent_y(0)),
                             std::abs(geometry.direction_tangent_y(geometry.height_cells() - 1))) +
                    spread * std::abs(plan.direction_step_tan_y);
  plan.max_direction_sin_x = tx / std::sqrt(1 + tx * tx);
  plan.max_direction_sin_y = ty / std::sqrt(1 + ty * ty);
  plan.mask_offset_x_um = config.assembly.offset_x_um;
  plan.mask_offset_y_um = config.assembly.offset_y_um;
  return plan;
}

// ---------------------------------------------------------------------------------------------
namespace {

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

// ---------------------------------------------------------------------------------------------
struct KirchhoffSimulator::Wavelength {
  std::size_t index = 0;
  double lambda = 0;
  int n = 0;           // samples per pixel side
  double h = 0;        // sample pitch
  int mx = 0, my = 0;  // FFT grid
  // A phase mask's coefficients at this wavelength: step c_m(k) + closed A(k)
  // (common/optics/mask_transmission.h); unused for an amplitude mask (step 1, closed 0).
  std::complex<float> step = 1, closed = 0;
  // A profile mask's own spectrum at this wavelength (null: the shared one).
  std::unique_ptr<MaskSpectrum> spectrum;
  int stride = 0;                      // row pitch of the grid in memory: mx up to 64 bytes
  int kbx = 0;                         // band columns |kx| <= kbx
  std::vector<std::complex<float>> e;  // [my][2 kbx + 1]: 1/2 exp(i 2 pi z w) (weight) (shift)
  std::vector<float> q;                // [my][2 kbx + 1]: 1 / (lambda w); 0 outside the band
  int sensor_columns = 0, sensor_rows = 0;
  int first_column = 0, first_row = 0;  // grid indices of sensor sample 0 (mod m)
  std::unique_ptr<fft::ComplexFftLines<float>> columns_low, columns_high, row;
};

namespace {

// The layout of one wavelength's grid (KirchhoffSimulator's constructor and its footprint).
struct BandLayout {
  int n = 0;           // samples per pixel side
  int mx = 0, my = 0;  // FFT grid
  int stride = 0;      // row pitch in memory: mx up to 64 bytes
  int kbx = 0;         // band columns |kx| <= kbx
  int sensor_columns = 0, sensor_rows = 0;
};

BandLayout band_layout(const CameraGeometry& geometry, const SimulationPlan& plan,
                       std::size_t index) {
  const int binning = geometry.config().binning;
  BandLayout layout;
  layout.n = plan.samples_per_pixel[index];
  layout.mx = plan.period_cells_x * binning * layout.n;
  layout.my = plan.period_cells_y * binning * layout.n;
  constexpr int kAlignedComplex = 64 / int(sizeof(std::complex<float>));
  layout.stride = (layout.mx + kAlignedComplex - 1) / kAlignedComplex * kAlignedComplex;
  layout.kbx =
      static_cast<int>(std::floor(plan.band_sin * plan.period_x_um / plan.wavelengths_um[index]));
  layout.sensor_columns = geometry.width_cells() * binning * layout.n;
  layout.sensor_rows = geometry.height_cells() * binning * layout.n;
  return layout;
}

// The mask spectrum's extent: every band column of every direction's tilt, and 2 to spare.
std::array<int, 2> spectrum_limits(const SimulationPlan& plan) {
  const double lambda_min =
      *std::min_element(plan.wavelengths_um.begin(), plan.wavelengths_um.end());
  return {static_cast<int>(std::ceil((plan.band_sin + plan.max_direction_sin_x) * plan.period_x_um /
                                     lambda_min)) +
              2,
          static_cast<int>(std::ceil((plan.band_sin + plan.max_direction_sin_y) * plan.period_y_um /
                                     lambda_min)) +
              2};
}

}  // namespace

SimulatorFootprint simulator_footprint(const CameraGeometry& geometry, const SimulationPlan& plan) {
  constexpr std::uint64_t kComplex = sizeof(std::complex<float>);
  const auto [kx_max, ky_max] = spectrum_limits(plan);
  const auto raster_rows = std::uint64_t(geometry.mask_raster_height_px());
  SimulatorFootprint footprint;
  // The spectrum and, while it is built, its row transforms (kx >= 0 of every raster row).
  footprint.shared_bytes =
      std::uint64_t(2 * kx_max + 1) * std::uint64_t(2 * ky_max + 1) * kComplex +
      raster_rows * std::uint64_t(kx_max + 1) * kComplex;
  std::uint64_t rows = 0;
  for (std::size_t index = 0; index < plan.wavelengths_um.size(); ++index) {
    const auto band = band_layout(geometry, plan, index);
    // e (complex) and q (float) per band sample.
    footprint.shared_bytes +=
        std::uint64_t(band.my) * std::uint64_t(2 * band.kbx + 1) * (kComplex + sizeof(float));
    footprint.per_thread_bytes += std::uint64_t(band.stride) * std::uint64_t(band.my) * kComplex;
    rows = std::max(rows, std::uint64_t(band.stride) * std::uint64_t(band.sensor_rows));
  }
  footprint.per_thread_bytes += rows * kComplex;
  return footprint;
}

KirchhoffSimulator::KirchhoffSimulator(const CameraGeometry& geometry, const MaskRaster& raster,
                                       const SimulationPlan& plan, FieldWeighting weighting,
                                       fft::Planning planning)
    : geometry_(geometry), plan_(plan) {
  const double z = geometry.config().mask_distance_um;
  const double pitch = geometry.config().pixel_pitch_um;
  const int binning = geometry.config().binning;
  const auto [kx_max, ky_max] = spectrum_limits(plan);
  phase_ = raster.model.phase;
  if (!raster.model.profile)
    spectrum_ =
        std::make_unique<MaskSpectrum>(raster, plan.period_x_um, plan.period_y_um, kx_max, ky_max,
                                       plan.mask_offset_x_um, plan.mask_offset_y_um);

  using Placement = fft::ComplexFftLines<float>::Placement;
  for (std::size_t index = 0; index < plan.wavelengths_um.size(); ++index) {
    auto band = std::make_unique<Wavelength>();
    band->index = index;
    band->lambda = plan.wavelengths_um[index];
    if (raster.model.profile)
      band->spectrum = std::make_unique<MaskSpectrum>(raster, band->lambda, plan.period_x_um,
                                                      plan.period_y_um, kx_max, ky_max,
                                                      plan.mask_offset_x_um, plan.mask_offset_y_um);
    if (phase_) {
      const auto levels = raster.model.levels(band->lambda);
      band->step = std::complex<float>(levels.open - levels.closed);
      band->closed = std::complex<float>(levels.closed);
    }
    const auto layout = band_layout(geometry, plan, index);
    band->n = layout.n;
    band->h = pitch / band->n;
    band->mx = layout.mx;
    band->my = layout.my;
    band->stride = layout.stride;
    band->kbx = layout.kbx;
    if (2 * band->kbx + 1 > band->mx)
      throw InternalError("sample pitch too coarse for the propagated band");
    band->sensor_columns = layout.sensor_columns;
    band->sensor_rows = layout.sensor_rows;
    // Sample i sits at -W/2 + (i + 1/2) h = (first + i) h + shift, 0 <= shift < h.
    const double x0 = -0.5 * geometry.width_cells() * binning * pitch + 0.5 * band->h;
    const double y0 = -0.5 * geometry.height_cells() * binning * pitch + 0.5 * band->h;
    band->first_column = static_cast<int>(std::floor(x0 / band->h + 1e-9));
    band->first_row = static_cast<int>(std::floor(y0 / band->h + 1e-9));
    const double shift_x = x0 - band->first_column * band->h;
    const double shift_y = y0 - band->first_row * band->h;

    const int width = 2 * band->kbx + 1;
    band->e.assign(std::size_t(band->my) * width, 0);
    band->q.assign(std::size_t(band->my) * width, 0);
    const double inverse_lambda2 = 1 / (band->lambda * band->lambda);
    const double outer2 = plan.band_sin * plan.band_sin * inverse_lambda2;
    for (int jy = 0; jy < band->my; ++jy) {
      const int ky = jy < band->my / 2 ? jy : jy - band->my;
      const double gy = ky / plan.period_y_um;
      for (int c = 0; c < width; ++c) {
        const int kx = c - band->kbx;
        const double gx = kx / plan.period_x_um;
        const double g2 = gx * gx + gy * gy;
        if (g2 >= outer2) continue;
        const double w = std::sqrt(inverse_lambda2 - g2);
        const double lambda_w = band->lambda * w;  // cos of the propagation angle
        const double sin_phi = band->lambda * std::sqrt(g2);
        double taper = 1;
        if (sin_phi > plan_.taper_start_sin)
          taper = 0.5 * (1 + std::cos(kPi * (sin_phi - plan_.taper_start_sin) /
                                      (plan_.band_sin - plan_.taper_start_sin)));
        const double amplitude =
            0.5 * taper * (weighting == FieldWeighting::flux ? std::sqrt(lambda_w) : 1.0);
        const double phase = 2 * kPi * (z * w + gx * shift_x + gy * shift_y);
        band->e[std::size_t(jy) * width + c] = std::complex<float>(std::polar(amplitude, phase));
        band->q[std::size_t(jy) * width + c] = static_cast<float>(1 / lambda_w);
      }
    }
    // The band's columns kx >= 0 (grid columns 0 .. kbx) and kx < 0 (mx - kbx .. mx - 1), then
    // the sensor rows; every line starts where the workspace puts it (aligned rows).
    band->columns_low = std::make_unique<fft::ComplexFftLines<float>>(
        band->my, band->kbx + 1, band->stride, 1, fft::Direction::inverse, Placement::in_place,
        planning, 0);
    band->columns_high = std::make_unique<fft::ComplexFftLines<float>>(
        band->my, band->kbx, band->stride, 1, fft::Direction::inverse, Placement::in_place,
        planning, std::size_t(band->mx - band->kbx));
    band->row = std::make_unique<fft::ComplexFftLines<float>>(band->mx, 1, 1, band->stride,
                                                              fft::Direction::inverse,
                                                              Placement::out_of_place, planning, 0);
    bands_.push_back(std::move(band));
  }
}

KirchhoffSimulator::~KirchhoffSimulator() = default;

std::size_t KirchhoffSimulator::wavelengths() const {
  return bands_.size();
}

std::unique_ptr<KirchhoffSimulator::Workspace> KirchhoffSimulator::make_workspace() const {
  auto workspace = std::make_unique<Workspace>();
  std::size_t rows = 0;
  for (const auto& band : bands_) {
    workspace->grids.emplace_back(std::size_t(band->stride) * band->my, 0);
    rows = std::max(rows, std::size_t(band->stride) * band->sensor_rows);
  }
  workspace->rows.assign(rows, 0);
  return workspace;
}

void KirchhoffSimulator::propagate(double tangent_x, double tangent_y, const Wavelength& band,
                                   Workspace& workspace) const {
  const double norm = std::sqrt(1 + tangent_x * tangent_x + tangent_y * tangent_y);
  const double ux = tangent_x / norm, uy = tangent_y / norm;
  const float cos_incidence = static_cast<float>(1 / norm);
  const MaskSpectrum& spectrum = band.spectrum ? *band.spectrum : *spectrum_;
  // The tilt exp(i 2 pi f0.x), f0 = u_perp / lambda, snapped to the period's frequency grid.
  const int k0x = static_cast<int>(std::lround(ux * plan_.period_x_um / band.lambda));
  const int k0y = static_cast<int>(std::lround(uy * plan_.period_y_um / band.lambda));
  if (std::abs(k0x) + band.kbx > spectrum.kx_max() || std::abs(k0y) > spectrum.ky_max())
    throw InternalError(fmt::format(
        "direction tan ({:.3g}, {:.3g}) lies outside the planned range of directions (k0 {} {}, "
        "band {}, spectrum {} {})",
        tangent_x, tangent_y, k0x, k0y, band.kbx, spectrum.kx_max(), spectrum.ky_max()));
  const int width = 2 * band.kbx + 1;
  auto& grid = workspace.grids.at(band.index);
  // Snapping the tilt moves the pattern by z (tan(theta) - tan(theta_snapped)) per axis (up to
  // ~1 um, and differently at each wavelength, which would spoil the spectral quadrature); shift
  // it back with a separable phase ramp exp(-i 2 pi g . dx).
  const double sx = k0x * band.lambda / plan_.period_x_um,
               sy = k0y * band.lambda / plan_.period_y_um;
  const double sz = std::sqrt(std::max(1e-12, 1 - sx * sx - sy * sy));
  const double z = geometry_.config().mask_distance_um;
  const double shift_x = z * (tangent_x - sx / sz), shift_y = z * (tangent_y - sy / sz);
  auto& ramp_x = workspace.ramp_x;
  ramp_x.resize(std::size_t(width));
  for (int c = 0; c < width; ++c)
    ramp_x[c] = std::complex<float>(
        std::polar(1.0, -2 * kPi * (c - band.kbx) / plan_.period_x_um * shift_x));
  // Fill the band columns completely (so nothing of an earlier direction survives there); the
  // other columns are never written and stay zero.
  for (int jy = 0; jy < band.my; ++jy) {
    const int ky = jy < band.my / 2 ? jy : jy - band.my;
    const std::complex<float>* e = band.e.data() + std::size_t(jy) * width;
    const float* q = band.q.data() + std::size_t(jy) * width;
    std::complex<float>* out = grid.data() + std::size_t(jy) * band.stride;
    const int source_ky = ky - k0y;
    if (source_ky < -spectrum.ky_max() || source_ky > spectrum.ky_max()) {
      for (int c = 0; c < width; ++c) out[(c - band.kbx + band.mx) % band.mx] = 0;
      continue;
    }
    const std::complex<float>* coefficients = spectrum.row(source_ky) - k0x;
    const auto ramp_y =
        std::complex<float>(std::polar(1.0, -2 * kPi * ky / plan_.period_y_um * shift_y));
    if (phase_) {  // c(k) = step c_m(k) + closed A(k); the amplitude loop below stays as it was
      const std::complex<float>* aperture_x = spectrum.aperture_x() - k0x;
      const std::complex<float> aperture_y = band.closed * spectrum.aperture_y(source_ky);
      for (int c = 0; c < width; ++c) {
        const int kx = c - band.kbx;
        const int jx = kx >= 0 ? kx : band.mx + kx;
        out[jx] = q[c] == 0.0f ? std::complex<float>(0)
                               : (band.step * coefficients[kx] + aperture_y * aperture_x[kx]) *
                                     e[c] * (ramp_x[c] * ramp_y) * (1.0f + cos_incidence * q[c]);
      }
      continue;
    }
    for (int c = 0; c < width; ++c) {
      const int kx = c - band.kbx;
      const int jx = kx >= 0 ? kx : band.mx + kx;
      // H_K / 2-weighted: 1/2 [1 + cos(theta_i) / (lambda w)] exp(i 2 pi z w) (sqrt(lambda w)).
      out[jx] = q[c] == 0.0f ? std::complex<float>(0)
                             : coefficients[kx] * e[c] * (ramp_x[c] * ramp_y) *
                                   (1.0f + cos_incidence * q[c]);
    }
  }
  // Inverse transform: along y for the band columns only, then along x for the sensor rows.
  band.columns_low->execute(grid.data(), grid.data());
  band.columns_high->execute(grid.data() + (band.mx - band.kbx),
                             grid.data() + (band.mx - band.kbx));
  for (int i = 0; i < band.sensor_rows; ++i) {
    const int jy = ((band.first_row + i) % band.my + band.my) % band.my;
    band.row->execute(grid.data() + std::size_t(jy) * band.stride,
                      workspace.rows.data() + std::size_t(i) * band.stride);
  }
}

KirchhoffSimulator::SensorField KirchhoffSimulator::sensor_field(double tangent_x, double tangent_y,
                                                                 std::size_t wavelength,
                                                                 Workspace& workspace) const {
  const Wavelength& band = *bands_.at(wavelength);
  propagate(tangent_x, tangent_y, band, workspace);
  SensorField field;
  field.rows = band.sensor_rows;
  field.columns = band.sensor_columns;
  field.pitch_um = band.h;
  field.samples.resize(std::size_t(field.rows) * field.columns);
  for (int i = 0; i < band.sensor_rows; ++i)
    for (int j = 0; j < band.sensor_columns; ++j) {
      const int jx = ((band.first_column + j) % band.mx + band.mx) % band.mx;
      field.samples[std::size_t(i) * field.columns + j] =
          workspace.rows[std::size_t(i) * band.stride + jx];
    }
  return field;
}

std::vector<double> KirchhoffSimulator::cell_powers(double tangent_x, double tangent_y,
                                                    std::size_t wavelength,
                                                    Workspace& workspace) const {
  const Wavelength& band = *bands_.at(wavelength);
  propagate(tangent_x, tangent_y, band, workspace);
  const int cells_x = geometry_.width_cells(), cells_y = geometry_.height_cells();
  const int per_cell = geometry_.config().binning * band.n;  // samples per cell side
  std::vector<double> powers(std::size_t(cells_x) * cells_y, 0.0);
  std::vector<int> column_index(band.sensor_columns);
  for (int j = 0; j < band.sensor_columns; ++j)
    column_index[j] = ((band.first_column + j) % band.mx + band.mx) % band.mx;
  for (int i = 0; i < band.sensor_rows; ++i) {
    const std::complex<float>* row = workspace.rows.data() + std::size_t(i) * band.stride;
    double* cells = powers.data() + std::size_t(i / per_cell) * cells_x;
    for (int j = 0; j < band.sensor_columns; ++j)
      cells[j / per_cell] += std::norm(row[column_index[j]]);
  }
  // Sum of |V|^2 h^2 over the cell, relative to the cell's area.
  const double normalisation = 1.0 / (double(per_cell) * per_cell);
  for (auto& power : powers) power *= normalisation;
  return powers;
}

void KirchhoffSimulator::column(double tangent_x, double tangent_y, bool solid_angle_falloff,
                                float* out, Workspace& workspace) const {
  const std::size_t cells = std::size_t(geometry_.width_cells()) * geometry_.height_cells();
  std::vector<double> sum(cells, 0.0), spectral(cells);
  // The direction cell's mean response: s x s directions at the midpoints of its sub-cells, each
  // with its own solid angle (the s = 1 sample is the cell's centre, as before).
  const int s = std::max(1, plan_.direction_samples);
  for (int sy = 0; sy < s; ++sy)
    for (int sx = 0; sx < s; ++sx) {
      const double tx = tangent_x + ((sx + 0.5) / s - 0.5) * plan_.direction_step_tan_x;
      const double ty = tangent_y + ((sy + 0.5) / s - 0.5) * plan_.direction_step_tan_y;
      // A direction cell of the tan grid subtends d(tan x) d(tan y) cos^3(theta) steradians.
      const double cos_theta = 1 / std::sqrt(1 + tx * tx + ty * ty);
      const double solid_angle =
          (solid_angle_falloff ? cos_theta * cos_theta * cos_theta : 1.0) / (double(s) * s);
      std::fill(spectral.begin(), spectral.end(), 0.0);
      for (std::size_t index = 0; index < bands_.size(); ++index) {
        const auto powers = cell_powers(tx, ty, index, workspace);
        for (std::size_t i = 0; i < cells; ++i) spectral[i] += plan_.weights[index] * powers[i];
      }
      for (std::size_t i = 0; i < cells; ++i) sum[i] += spectral[i] * solid_angle;
    }
  for (std::size_t i = 0; i < cells; ++i) out[i] = static_cast<float>(sum[i]);
}

}  // namespace lwir::optics
