#include "common/recon/reconstructor.h"

#include <Eigen/Core>
#include <stdexcept>

#include "common/core/errors.h"

namespace lwir::recon {

Reconstructor Reconstructor::ustar(const UstarModel& model, int batch, fft::Planning planning) {
  Reconstructor result;
  result.batch_ = batch;
  result.n_ = model.size();
  result.fft_ = std::make_shared<UstarOperator>(model, batch, planning);
  return result;
}

Reconstructor Reconstructor::decoder(const ura::CodedAperture& aperture, double gain, int batch,
                                     fft::Planning planning) {
  UstarModel model;
  model.width = aperture.width;
  model.height = aperture.height;
  model.terms = 1;
  model.decoder = aperture.decoder;
  const std::size_t n = model.size();
  model.alpha.assign(n, gain);
  model.beta.assign(n, 1.0);
  model.u.assign(n, 0.0);
  model.v.assign(n, 0.0);
  return ustar(model, batch, planning);
}

Reconstructor Reconstructor::dense(std::vector<float> fstar, std::size_t n, int batch) {
  if (fstar.size() != n * n) throw InternalError("Reconstructor: F* is not n x n");
  Reconstructor result;
  result.batch_ = batch;
  result.n_ = n;
  result.fstar_ = std::move(fstar);
  return result;
}

Reconstructor Reconstructor::direct(const std::vector<float>& flat_response, int batch) {
  if (flat_response.empty()) throw InternalError("Reconstructor: no flat response");
  Reconstructor result;
  result.batch_ = batch;
  result.n_ = flat_response.size();
  result.gains_.resize(result.n_);
  for (std::size_t j = 0; j < result.n_; ++j)
    result.gains_[j] = flat_response[j] > 0 ? 1.0f / flat_response[j] : 0.0f;
  return result;
}

void Reconstructor::apply(const float* sensor, float* scene, int count) const {
  if (count < 0 || count > batch_) throw InternalError("Reconstructor: batch too large");
  if (fft_) return fft_->apply(sensor, scene, count);
  if (!gains_.empty()) {
    for (int frame = 0; frame < count; ++frame)
      for (std::size_t j = 0; j < n_; ++j)
        scene[std::size_t(frame) * n_ + j] = sensor[std::size_t(frame) * n_ + j] * gains_[j];
    return;
  }
  // Frames are columns of a column-major n x count matrix; F* is row-major.
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const auto n = Eigen::Index(n_);
  const Eigen::Map<const RowMajor> fstar(fstar_.data(), n, n);
  const Eigen::Map<const Eigen::MatrixXf> y(sensor, n, count);
  Eigen::Map<Eigen::MatrixXf> x(scene, n, count);
  x.noalias() = fstar * y;
}

}  // namespace lwir::recon
