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

}  // namespace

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
