#pragma once
// The prior-weighted fit of U* (docs/reconstruction.md): instead of the Frobenius distance to F*,
// which weighs every sensor-space direction alike, U* is fitted to what it must do on sensor
// images that actually occur,
//   J = (1/T) sum_t |U* y_t - t_t|^2,   y_t = F x_t + n_t,
// over T training scenes x_t drawn from a scene prior (recon::make_training_scenes) with the
// configured noise, and target t_t = x_t (the task itself) or F* y_t (the prior-weighted distance
// to F*). Every product with G_m is an FFT of the r x s grid, so an evaluation costs about 2 K
// complex FFTs per training scene (two real scenes ride in one complex transform) instead of a
// pass over the n^2 entries of F*.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/recon/measurement.h"
#include "common/recon/ustar.h"

namespace lwir::recon {

struct TrainingSet {
  std::size_t count = 0;       // T
  std::vector<double> sensor;  // y_t [T][n]
  std::vector<double> target;  // t_t [T][n]
};

// `count` scenes of recon::make_training_scenes(seed) measured by `camera`, scene t with the
// noise stream seed + 1 + t; targets x_t, or F* y_t when `fstar` (n x n, row-major) is given.
TrainingSet make_training_set(const SimulatedCamera& camera, const std::vector<float>* fstar,
                              std::size_t count, std::uint64_t seed);

class UstarSceneObjective {
 public:
  UstarSceneObjective(const TrainingSet& set, int width, int height, int terms);
  ~UstarSceneObjective();
  UstarSceneObjective(const UstarSceneObjective&) = delete;
  UstarSceneObjective& operator=(const UstarSceneObjective&) = delete;

  // J for `model` and, if `gradient` is given, adds dJ/dparameters in ustar_layout order.
  double evaluate(const UstarModel& model, std::vector<double>* gradient, bool fit_decoder) const;

  // The Gauss-Newton diagonal of J's Hessian at `model`, in ustar_layout order: the curvature of
  // each parameter alone. The fit rescales its parameters by 1/sqrt of it (Jacobi
  // preconditioning): the blocks alpha, beta, g, u, v differ in curvature by orders of magnitude,
  // and L-BFGS's scalar initial Hessian otherwise crawls along the flat ones.
  std::vector<double> curvature(const UstarModel& model, bool fit_decoder) const;

 private:
  struct Buffers;
  const TrainingSet& set_;
  int width_, height_, terms_;
  std::size_t n_, pairs_;
  bool parallel_;
  std::unique_ptr<Buffers> buffers_;
};

}  // namespace lwir::recon
