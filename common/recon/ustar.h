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

// What the fit minimises (docs/reconstruction.md): the Frobenius distance to F* plus the
// flat-field term (the paper's eq. 4 and our pin), or the error on simulated training scenes
// (recon/ustar_scene_objective.h) against the scene itself or against F* y.
enum class UstarObjective { frobenius, scenes };
enum class SceneTarget { truth, fstar };

struct UstarConfig {
  UstarObjective objective = UstarObjective::frobenius;
  SceneTarget scene_target = SceneTarget::truth;
  int training_scenes = 256;
  // Weight of the flat-field term (0: the paper's plain eq. 4; see docs/reconstruction.md).
  // Only with the Frobenius objective: the training scenes include smooth ones.
  double flat_field_weight = 1.0;
  // Number K of gain-decoder-gain terms (1: the paper's eq. 3). Each one more costs one FFT pair
  // per frame and lets U* follow how a plate's efficiency varies with the incidence angle.
  int terms = 1;
  // false: every G_m is the exact URA decoder (the paper). true: the kernels g_m are fitted too,
  // starting from the URA decoder, so that U* can undo the blur of the real PSFs and carry the
  // regularisation of F* (docs/reconstruction.md).
  bool fit_decoder = true;
  int max_iterations = 500;
  double gradient_tolerance = 1e-10;  // relative: |grad| <= tol * |x|
  int history = 10;                   // L-BFGS memory
  int initial_alternations = 3;
};
UstarConfig parse_ustar_config(config::ConfigNode& node);

// U* = sum_m diag(alpha_m) G_m diag(beta_m) + u v^T, G_m[i][p] = g_m[p - i] (cyclic, 2-D).
struct UstarModel {
  int width = 0, height = 0;        // r, s
  int terms = 1;                    // K
  std::vector<double> decoder;      // g [K][s][r]
  std::vector<double> alpha, beta;  // [K][n]
  std::vector<double> u, v;         // [n]
  std::size_t size() const { return std::size_t(width) * height; }
};

// The parameter vector of the fit: alpha [K n], beta [K n], u [n], v [n], then g [K n] when the
// decoder is fitted.
struct UstarLayout {
  std::size_t n = 0;
  int terms = 1;
  bool fit_decoder = false;
  std::size_t alpha(int m) const { return std::size_t(m) * n; }
  std::size_t beta(int m) const { return std::size_t(terms + m) * n; }
  std::size_t u() const { return 2 * std::size_t(terms) * n; }
  std::size_t v() const { return u() + n; }
  std::size_t decoder(int m) const { return v() + n + std::size_t(m) * n; }
  std::size_t count() const { return v() + n + (fit_decoder ? std::size_t(terms) * n : 0); }
};
UstarLayout ustar_layout(const UstarModel& model, bool fit_decoder);
std::vector<double> pack_ustar(const UstarModel& model, const UstarLayout& layout);
void unpack_ustar(const double* parameters, const UstarLayout& layout, UstarModel& model);

// sum_{i,p} (U*_ip - F*_ip)^2 and, if `gradient`, its gradient in `layout` order.
double ustar_objective(const UstarModel& model, const std::vector<float>& fstar,
                       std::vector<double>* gradient, bool fit_decoder = false);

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
// Adds the term's value to the return and its gradient to `gradient` (laid out as above).
double flat_field_objective(const UstarModel& model, const FlatFieldTerm& term,
                            std::vector<double>* gradient, bool fit_decoder = false);

// Closed-form start, term by term on what the earlier terms leave: alternating least squares for
// alpha_m, beta_m (and g_m when fitted) from the URA decoder, then the leading singular pair of
// the final residual for u, v (power iteration).
UstarModel initial_ustar(const std::vector<float>& fstar, const ura::CodedAperture& aperture,
                         int alternations, bool fit_decoder = false, int terms = 1);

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

class UstarSceneObjective;

// L-BFGS from initial_ustar on the Frobenius objective (+ the flat-field term, if given) or, when
// `scenes` is given, on the training-scene objective alone.
UstarModel fit_ustar(const std::vector<float>& fstar, const ura::CodedAperture& aperture,
                     const UstarConfig& config, UstarFitReport& report,
                     const FlatFieldTerm* flat_field = nullptr,
                     const UstarSceneObjective* scenes = nullptr);

// The one U* operator of reconstruct and kaist-synth: x = sum_m alpha_m .* (G_m (beta_m .* y)) +
// u (v . y) for a batch of frames [batch][s][r], by batched FFTs (float). Two real frames ride in
// one complex transform (real and imaginary part; G_m has a real kernel, so they do not mix):
// K complex FFT pairs per two frames. (FFTW's real transforms of the paper's prime width 127 are
// about 3x slower than this; docs/reconstruction.md.)
class UstarOperator {
 public:
  // `planning`: measure (FFTW tries algorithms once, seconds) pays off for long batches of frames.
  UstarOperator(const UstarModel& model, int batch,
                fft::Planning planning = fft::Planning::estimate);
  int batch() const { return batch_; }
  std::size_t frame_size() const { return model_size_; }
  // `sensor` and `scene` hold batch frames each; a batch may be shorter (count <= batch).
  void apply(const float* sensor, float* scene, int count) const;

 private:
  int batch_;
  std::size_t model_size_;
  int terms_;
  std::vector<float> alpha_, beta_, u_, v_;            // alpha, beta [K][n]
  std::vector<std::complex<float>> decoder_spectrum_;  // [K][n], conj(g^)/n
  std::unique_ptr<fft::ComplexFft2d<float>> fft_;      // (batch + 1) / 2 frames
  mutable std::vector<std::complex<float>> work_;
};

}  // namespace lwir::recon
