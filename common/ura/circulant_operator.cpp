#include "common/ura/circulant_operator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/core/errors.h"

namespace lwir::ura {

template <class Real>
CirculantOperator2d<Real>::CirculantOperator2d(int height, int width,
                                               const std::vector<double>& kernel)
    : fft_(height, width) {
  if (kernel.size() != fft_.real_size())
    throw InternalError("CirculantOperator2d: kernel size does not match the grid");
  const std::vector<Real> real_kernel(kernel.begin(), kernel.end());
  kernel_spectrum_.resize(fft_.spectrum_size());
  fft_.forward(real_kernel.data(), kernel_spectrum_.data());
}

template <class Real>
void CirculantOperator2d<Real>::apply(const Real* in, Real* out, bool conjugate) const {
  std::vector<std::complex<Real>> spectrum(fft_.spectrum_size());
  fft_.forward(in, spectrum.data());
  const Real scale = Real(1) / static_cast<Real>(fft_.real_size());
  for (std::size_t i = 0; i < spectrum.size(); ++i) {
    const auto& k = kernel_spectrum_[i];
    spectrum[i] *= (conjugate ? std::conj(k) : k) * scale;
  }
  fft_.inverse(spectrum.data(), out);
}

template <class Real>
void CirculantOperator2d<Real>::convolve(const Real* x, Real* y) const {
  apply(x, y, false);
}

template <class Real>
void CirculantOperator2d<Real>::correlate(const Real* y, Real* x) const {
  apply(y, x, true);
}

namespace {
std::vector<double> pattern_as_double(const CodedAperture& aperture) {
  return std::vector<double>(aperture.pattern.begin(), aperture.pattern.end());
}
}  // namespace

template <class Real>
IdealCodedApertureSystem<Real>::IdealCodedApertureSystem(const CodedAperture& aperture)
    : imaging_(aperture.height, aperture.width, pattern_as_double(aperture)),
      decoding_(aperture.height, aperture.width, aperture.decoder) {}

template <class Real>
void IdealCodedApertureSystem<Real>::image(const Real* scene, Real* sensor) const {
  imaging_.convolve(scene, sensor);
}

template <class Real>
void IdealCodedApertureSystem<Real>::decode(const Real* sensor, Real* scene) const {
  // x[i] = sum_p g[p - i] y[p]; with y = a * x this is sum_j x[j] sum_m g[m] a[m + i - j] = x[i].
  decoding_.correlate(sensor, scene);
}

template class CirculantOperator2d<float>;
template class CirculantOperator2d<double>;
template class IdealCodedApertureSystem<float>;
template class IdealCodedApertureSystem<double>;

}  // namespace lwir::ura

namespace lwir::ura {
double decoder_error(const CodedAperture& aperture) {
  // decode(image(delta)) is the correlation of decoder and pattern evaluated at every shift.
  const IdealCodedApertureSystem<double> system(aperture);
  std::vector<double> delta(system.size(), 0.0), sensor(system.size()), decoded(system.size());
  delta[0] = 1.0;
  system.image(delta.data(), sensor.data());
  system.decode(sensor.data(), decoded.data());
  double error = 0.0;
  for (std::size_t i = 0; i < decoded.size(); ++i)
    error = std::max(error, std::abs(decoded[i] - delta[i]));
  return error;
}
}  // namespace lwir::ura
