#pragma once
// The mask's Fourier-series coefficients over the simulation period (paper eq. 5 in the
// spectral domain; physics notes section 2): amplitude rasters and profile (phase) rasters.
#include <complex>
#include <cstddef>
#include <vector>

#include "common/optics/mask_artifact.h"

namespace lwir::optics {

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

}  // namespace lwir::optics
