#pragma once
// The fast approximation of the regularised inverse (paper eqs. 3-4):
//   U* = diag(alpha) G diag(beta) + u v^T,   G = U^-1, the exact URA decoder as a BCCB operator,
// fitted to F* in the Frobenius norm with L-BFGS (LBFGSpp, strong Wolfe line search) and analytic
// gradients, streaming over F* with index arithmetic (G is never formed). Applying U* costs one
// FFT pair per frame.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/config/config_node.h"
#include "common/fft/fft.h"
#include "common/ura/coded_aperture.h"

namespace lwir::recon {

struct UstarConfig {
  // Weight of the flat-field term (0: the paper's plain eq. 4; see docs/reconstruction.md).
  double flat_field_weight = 1.0;
  int max_iterations = 500;
  double gradient_tolerance = 1e-10;  // relative: |grad| <= tol * |x|
  int history = 10;                   // L-BFGS memory
  int initial_alternations = 3;
};
UstarConfig parse_ustar_config(config::ConfigNode& node);

struct UstarModel {
  int width = 0, height = 0;              // r, s
  std::vector<double> decoder;            // g [s][r]: G[i][p] = g[p - i] (cyclic, 2-D)
  std::vector<double> alpha, beta, u, v;  // [n] each
  std::size_t size() const { return std::size_t(width) * height; }
};

// sum_{i,p} (alpha_i G_ip beta_p + u_i v_p - F*_ip)^2 and its gradient (alpha, beta, u, v order).
double ustar_objective(const UstarModel& model, const std::vector<float>& fstar,
                       std::vector<double>* gradient);

// An extra term w |U* y - F* y|^2 for one sensor image y (the response to a flat scene): it pins
// each direction's gain for smooth scenes, which the Frobenius norm weighs as 1 direction in n.
struct FlatFieldTerm {
  std::vector<double> sensor;  // y = F 1
  std::vector<double> target;  // F* y
  double weight = 0;           // absolute
};
// y = F 1, target F* y, weight = relative_weight ||F*||_F^2 / |F* y|^2 (F, F*: n x n row-major).
FlatFieldTerm make_flat_field_term(const std::vector<float>& f, const std::vector<float>& fstar,
                                   std::size_t n, double relative_weight);
// Adds the term's value to the return and its gradient to `gradient` (same layout as above).
double flat_field_objective(const UstarModel& model, const FlatFieldTerm& term,
                            std::vector<double>* gradient);

// Closed-form start: alternating least squares for alpha, beta with u = v = 0, then the leading
// singular pair of the residual for u, v (power iteration).
UstarModel initial_ustar(const std::vector<float>& fstar, const ura::CodedAperture& aperture,
                         int alternations);

struct UstarFitReport {
  int iterations = 0;
  int evaluations = 0;
  double seconds = 0;
  double initial_objective = 0, objective = 0;
  double relative_error = 0;              // ||U* - F*||_F / ||F*||_F
  double flat_field_error = 0;            // |U* y - F* y| / |F* y| for the flat-field term, if any
  std::vector<double> objective_history;  // per evaluation
  std::string stop_reason;                // set when the line search gave up
};

UstarModel fit_ustar(const std::vector<float>& fstar, const ura::CodedAperture& aperture,
                     const UstarConfig& config, UstarFitReport& report,
                     const FlatFieldTerm* flat_field = nullptr);

// The one U* operator of reconstruct and kaist-synth: x = alpha .* (G (beta .* y)) + u (v . y)
// for a batch of frames [batch][s][r], by batched real FFTs (float).
class UstarOperator {
 public:
  UstarOperator(const UstarModel& model, int batch);
  int batch() const { return batch_; }
  std::size_t frame_size() const { return model_size_; }
  // `sensor` and `scene` hold batch frames each; a batch may be shorter (count <= batch).
  void apply(const float* sensor, float* scene, int count) const;

 private:
  int batch_;
  std::size_t model_size_;
  std::vector<float> alpha_, beta_, u_, v_;
  std::vector<std::complex<float>> decoder_spectrum_;
  std::unique_ptr<fft::RealFft2d<float>> fft_;
  mutable std::vector<float> work_;
  mutable std::vector<std::complex<float>> spectrum_;
};

}  // namespace lwir::recon
