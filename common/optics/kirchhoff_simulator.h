#pragma once
// The imaging-matrix simulator (paper eq. 5, section 4.4; physics notes section 2): for a plane
// wave from each direction of the grid, the field behind the mask on the sensor plane by the
// angular spectrum with the Kirchhoff transfer function
//   H_K(g) = 1/2 [1 + cos(theta_i) / (lambda w)] exp(i 2 pi z w),  w = sqrt(lambda^-2 - |g|^2),
// band-limited to the angles that connect mask and sensor. The tilt is a shift of the mask's
// Fourier coefficients, which are computed once; each (direction, wavelength) costs one pruned
// inverse 2-D FFT. The flux through the sensor plane is integrated over 17 um pixels, binned into
// cells, and summed over the spectral nodes. See docs/simulation.md.
#include <complex>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "common/config/config_node.h"
#include "common/fft/fft.h"
#include "common/optics/as_built_record.h"
#include "common/optics/assembly.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/mask_artifact.h"
#include "common/optics/mask_roll.h"
#include "common/optics/spectrum.h"

namespace lwir::optics {

struct SimulationConfig {
  double band_limit_deg = 0;  // 0: the widest axis-aligned angle connecting mask and sensor
  double band_taper_deg = 5;  // raised-cosine roll-off over the last degrees below the limit
  double max_sample_pitch_wavelengths = 0.5;  // sensor sampling pitch <= this x lambda
  bool solid_angle_falloff = true;            // scale columns by the direction cell's solid angle
  // Each column the mean over s x s directions spread over its direction cell (midpoints of an
  // s x s grid in tan), not the cell's centre alone: a focusing element's spot is smaller than a
  // cell, and the centre sample then aliases (a uniform scene through an f/1 lens gave the
  // paraxial 1.25x, not the etendue's 1x; docs/simulation.md, "Direction cells").
  int direction_samples = 1;
  double checkpoint_interval_s = 120;
  // How the simulated camera was assembled (optics/assembly.h; keys mask_offset_x_um,
  // mask_offset_y_um, gap_change_um, mask_roll_deg): the mask design and the direction grid stay
  // nominal.
  Assembly assembly;
  // How the rolled raster is resampled: nearest (the default; piecewise constant in the angle)
  // or bilinear (continuous in the angle: the as-built cameras of calibrate).
  RollResampling mask_roll_resampling = RollResampling::nearest;
  // An as-built camera's calibration record (`calibration`; read only when given).
  std::optional<AsBuiltRecord> as_built;
};

SimulationConfig parse_simulation_config(config::ConfigNode& node);

// Everything derived from the configs before any mask data is read.
struct SimulationPlan {
  double band_sin = 0;         // propagated: |g| lambda < band_sin
  double taper_start_sin = 0;  // full weight below, raised-cosine roll-off to zero at band_sin
  int period_cells_x = 0, period_cells_y = 0;
  double period_x_um = 0, period_y_um = 0;
  std::vector<double> wavelengths_um, weights;
  std::vector<int> samples_per_pixel;  // per wavelength
  double max_direction_sin_x = 0, max_direction_sin_y = 0;
  double mask_offset_x_um = 0, mask_offset_y_um = 0;          // the mask's lateral misalignment
  int direction_samples = 1;                                  // per axis, per direction cell
  double direction_step_tan_x = 0, direction_step_tan_y = 0;  // the direction grid's steps
};

// `geometry`: the nominal camera (its direction grid); the band and period follow the assembled
// gap, mask_distance_um + config.gap_change_um.
SimulationPlan plan_simulation(const CameraGeometry& geometry, const SimulationConfig& config,
                               const SpectralNodes& spectral);

// Memory of a KirchhoffSimulator for `plan` (the same layout as its constructor): what all threads
// share (the mask spectrum, its build's row transforms, the per-wavelength transfer tables) and
// what each thread's Workspace holds (one FFT grid per wavelength and the sensor rows). Used by
// the resource estimate before any work (common/pipeline/resource_estimate.h).
struct SimulatorFootprint {
  std::uint64_t shared_bytes = 0;
  std::uint64_t per_thread_bytes = 0;
};
SimulatorFootprint simulator_footprint(const CameraGeometry& geometry, const SimulationPlan& plan);

// Fourier-series coefficients c(k) = T(k / P) / (Px Py) of the mask (exact for its square raster
// pixels) for |kx| <= kx_max, |ky| <= ky_max; the mask centred at (offset_x_um, offset_y_um).
class MaskSpectrum {
 public:
  MaskSpectrum(const MaskRaster& raster, double period_x_um, double period_y_um, int kx_max,
               int ky_max, double offset_x_um = 0, double offset_y_um = 0);
  // The same for a complex transmission: a profile raster (model.profile) at `lambda_um`.
  MaskSpectrum(const MaskRaster& raster, double lambda_um, double period_x_um, double period_y_um,
               int kx_max, int ky_max, double offset_x_um = 0, double offset_y_um = 0);
  int kx_max() const { return kx_max_; }
  int ky_max() const { return ky_max_; }
  std::complex<float> at(int kx, int ky) const {
    return data_[std::size_t(ky + ky_max_) * row_ + std::size_t(kx + kx_max_)];
  }
  // A row of coefficients, indexable by kx in [-kx_max, kx_max].
  const std::complex<float>* row(int ky) const {
    return data_.data() + std::size_t(ky + ky_max_) * row_ + kx_max_;
  }
  // The coefficients of the raster's whole rectangle A (every pixel 1), which is separable:
  // A(kx, ky) = aperture_x()[kx] aperture_y(ky), aperture_x() indexable by kx in [-kx_max, kx_max]
  // (a phase mask transmits over all of it; common/optics/mask_transmission.h).
  const std::complex<float>* aperture_x() const { return aperture_x_.data() + kx_max_; }
  std::complex<float> aperture_y(int ky) const { return aperture_y_[std::size_t(ky + ky_max_)]; }

 private:
  void check_layout(const MaskRaster& raster, double period_x_um, double period_y_um, int& lx,
                    int& ly) const;
  void build_aperture(const MaskRaster& raster, double period_x_um, double period_y_um, int lx,
                      int ly, double offset_x_um, double offset_y_um);

  int kx_max_, ky_max_;
  std::size_t row_;
  std::vector<std::complex<float>> data_;
  std::vector<std::complex<float>> aperture_x_, aperture_y_;
};

enum class FieldWeighting {
  flux,   // sqrt(cos phi) per plane wave: |V|^2 integrates to the flux through the sensor plane
  field,  // the scalar field U itself (for comparisons with closed forms)
};

class KirchhoffSimulator {
 public:
  // `planning`: measure (the fast plans; import the run's wisdom first for the same bits in
  // every process, fft/fft_wisdom.h) or estimate (slower, the same bits everywhere).
  KirchhoffSimulator(const CameraGeometry& geometry, const MaskRaster& raster,
                     const SimulationPlan& plan, FieldWeighting weighting = FieldWeighting::flux,
                     fft::Planning planning = fft::Planning::measure);
  ~KirchhoffSimulator();

  // Per-thread scratch: one FFT grid per wavelength (each keeps its out-of-band columns zero
  // across directions, which a shared grid of another layout would not) and the transformed
  // sensor rows.
  struct Workspace {
    // Rows padded to a 64-byte multiple (stride >= mx), so that every row starts aligned.
    std::vector<fft::AlignedVector<std::complex<float>>> grids;  // [wavelength][my][stride]
    fft::AlignedVector<std::complex<float>> rows;                // [sensor rows][stride]
    std::vector<std::complex<float>> ramp_x;                     // [band columns]
  };
  std::unique_ptr<Workspace> make_workspace() const;

  std::size_t wavelengths() const;
  // Samples of the field on the sensor window at one wavelength: [rows][columns] with
  // sample (i, j) centred at (-Ws/2 + (j + 1/2) h, -Hs/2 + (i + 1/2) h), h = pixel pitch / n.
  struct SensorField {
    int rows = 0, columns = 0;
    double pitch_um = 0;
    std::vector<std::complex<float>> samples;
  };
  SensorField sensor_field(double tangent_x, double tangent_y, std::size_t wavelength,
                           Workspace& workspace) const;
  // Power on each cell [s][r] at one wavelength, relative to a unit plane wave at normal
  // incidence on one cell's area.
  std::vector<double> cell_powers(double tangent_x, double tangent_y, std::size_t wavelength,
                                  Workspace& workspace) const;
  // One column of F: the spectrally weighted cell powers, times the solid-angle factor if set.
  void column(double tangent_x, double tangent_y, bool solid_angle_falloff, float* out,
              Workspace& workspace) const;

 private:
  struct Wavelength;
  void propagate(double tangent_x, double tangent_y, const Wavelength& band,
                 Workspace& workspace) const;

  const CameraGeometry& geometry_;
  SimulationPlan plan_;
  std::unique_ptr<MaskSpectrum> spectrum_;
  bool phase_ = false;  // the mask's transmission levels differ from (open 1, closed 0)
  std::vector<std::unique_ptr<Wavelength>> bands_;
};

}  // namespace lwir::optics
