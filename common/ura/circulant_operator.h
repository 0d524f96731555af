#pragma once
// Block-circulant-with-circulant-blocks (BCCB) operators on a height x width periodic grid,
// applied by 2-D FFT in O(n log n): y = kernel * x (cyclic convolution) and its adjoint
// x = kernel (star) y (cyclic correlation). Never forms the n x n matrix.
#include <complex>
#include <vector>

#include "common/fft/fft.h"
#include "common/ura/coded_aperture.h"

namespace lwir::ura {

template <class Real>
class CirculantOperator2d {
 public:
  CirculantOperator2d(int height, int width, const std::vector<double>& kernel);

  int height() const { return fft_.height(); }
  int width() const { return fft_.width(); }
  std::size_t size() const { return fft_.real_size(); }

  // y[p] = sum_i kernel[(p - i) mod n] x[i]  (the matrix K with K[p][i] = kernel[p - i]).
  void convolve(const Real* x, Real* y) const;
  // x[i] = sum_p kernel[(p - i) mod n] y[p]  (K transpose).
  void correlate(const Real* y, Real* x) const;
  // The kernel's DFT (height x (width/2+1)), e.g. to check |A(f)|^2 = k - lambda.
  const std::vector<std::complex<Real>>& kernel_spectrum() const { return kernel_spectrum_; }

 private:
  void apply(const Real* in, Real* out, bool conjugate) const;

  fft::RealFft2d<Real> fft_;
  std::vector<std::complex<Real>> kernel_spectrum_;
};

// The ideal coded-aperture system on the direction grid (docs/conventions.md): U x is the cyclic
// convolution with the open/closed pattern, U^-1 y the cyclic correlation with the decoder.
template <class Real>
class IdealCodedApertureSystem {
 public:
  explicit IdealCodedApertureSystem(const CodedAperture& aperture);
  void image(const Real* scene, Real* sensor) const;   // U x
  void decode(const Real* sensor, Real* scene) const;  // U^-1 y
  std::size_t size() const { return imaging_.size(); }

 private:
  CirculantOperator2d<Real> imaging_;
  CirculantOperator2d<Real> decoding_;
};

extern template class CirculantOperator2d<float>;
extern template class CirculantOperator2d<double>;
extern template class IdealCodedApertureSystem<float>;
extern template class IdealCodedApertureSystem<double>;

}  // namespace lwir::ura

namespace lwir::ura {
// max_t | sum_m decoder[m] pattern[m + t] - delta(t) |, by FFT: 0 up to rounding for an exact
// decoder. The ura stage refuses to write a pattern whose decoder fails this.
double decoder_error(const CodedAperture& aperture);
}  // namespace lwir::ura
