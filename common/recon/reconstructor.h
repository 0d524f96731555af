#pragma once
// Sensor images to scenes in batches with one of the three methods of `reconstruct`: U* (FFT,
// the default), the plain URA decoder (one flat-field gain, FFT) or the dense F* (matrix product).
#include <memory>
#include <string>
#include <vector>

#include "common/fft/fft.h"
#include "common/recon/ustar.h"
#include "common/ura/coded_aperture.h"

namespace lwir::recon {

class Reconstructor {
 public:
  // Estimated FFT plans (the default) give the same bits in every process, which the studies and
  // resumable datasets need. Measured plans (fft::Planning::measure: the reconstruct stage, the
  // benchmark) cost a second or so once and give faster frames, but FFTW picks them by timing, so
  // the last bits can differ from one process to the next.
  static Reconstructor ustar(const UstarModel& model, int batch,
                             fft::Planning planning = fft::Planning::estimate);
  // x = gain * U^-1 y.
  static Reconstructor decoder(const ura::CodedAperture& aperture, double gain, int batch,
                               fft::Planning planning = fft::Planning::estimate);
  // x = F* y with F* [n][n] row-major.
  static Reconstructor dense(std::vector<float> fstar, std::size_t n, int batch);

  int batch() const { return batch_; }
  std::size_t frame_size() const { return n_; }
  // `count` <= batch frames [count][n] in, [count][n] out.
  void apply(const float* sensor, float* scene, int count) const;

 private:
  Reconstructor() = default;
  int batch_ = 0;
  std::size_t n_ = 0;
  std::shared_ptr<UstarOperator> fft_;  // U* or the decoder as a one-term U*
  std::vector<float> fstar_;
};

}  // namespace lwir::recon
