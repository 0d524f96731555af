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
#include <vector>

#include "common/fft/fft.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/mask_artifact.h"
#include "common/optics/mask_spectrum.h"
#include "common/optics/simulation_plan.h"

namespace lwir::optics {

// Memory of a KirchhoffSimulator for `plan` (the same layout as its constructor): what all threads
// share (the mask spectrum, its build's row transforms, the per-wavelength transfer tables) and
// what each thread's Workspace holds (one FFT grid per wavelength and the sensor rows). Used by
// the resource estimate before any work (common/pipeline/resource_estimate.h).
struct SimulatorFootprint {
  std::uint64_t shared_bytes = 0;
  std::uint64_t per_thread_bytes = 0;
};
SimulatorFootprint simulator_footprint(const CameraGeometry& geometry, const SimulationPlan& plan);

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
