#pragma once
// Tikhonov-regularised inverse of the imaging matrix (paper eq. 2; physics notes section 6):
// F* = (F^T F + mu I)^-1 F^T = V diag(s / (s^2 + mu)) U^T from the SVD F = U diag(s) V^T, and the
// choice of mu by the reconstruction error on simulated noisy scenes (as the paper tunes its
// parameters with the simulator) or by generalised cross-validation.
#include <cstdint>
#include <string>
#include <vector>

#include "common/config/config_node.h"
#include "common/recon/measurement.h"

namespace lwir::recon {

struct TikhonovConfig {
  std::string mu_choice = "error";  // "error", "gcv" or "fixed"
  double mu = 0;                    // fixed: mu relative to s_max^2
  double mu_relative_min = 1e-9, mu_relative_max = 1.0;
  int mu_points = 49;
  int test_scenes = 12;
};
TikhonovConfig parse_tikhonov_config(config::ConfigNode& node);

// A dense n x n matrix, row-major, double.
struct DenseMatrix {
  std::size_t rows = 0, columns = 0;
  std::vector<double> values;
};

struct SingularValueDecomposition {
  std::size_t n = 0;
  std::vector<double> u;   // [n][n] row-major, columns are left singular vectors
  std::vector<double> s;   // descending
  std::vector<double> vt;  // [n][n] row-major, rows are right singular vectors
};
// LAPACK dgesdd of a square matrix; takes the matrix by value so that callers that no longer need
// it can move it in (dgesdd overwrites it; at the paper's size this saves 1 GB).
SingularValueDecomposition singular_value_decomposition(DenseMatrix f);

struct MuSweep {
  std::vector<double> mu;     // absolute
  std::vector<double> error;  // mean relative squared reconstruction error over the test scenes
  std::vector<double> gcv;    // mean GCV value over the test scenes
};

// Reconstruction error and GCV for each mu, for scenes x_t with y_t = F x_t + noise (F applied as
// U diag(s) V^T); all in the SVD basis, O(n) per (mu, scene) after three products per scene.
MuSweep sweep_mu(const SingularValueDecomposition& svd,
                 const std::vector<std::vector<double>>& scenes, double noise_sigma,
                 std::uint64_t seed, const std::vector<double>& mu_values);

// F* = V diag(s / (s^2 + mu)) U^T, as float32 [n][n] (rows: directions, columns: sensor cells).
std::vector<float> tikhonov_inverse(const SingularValueDecomposition& svd, double mu);

// Full-scale signal: max over sensor cells of F times a scene of all ones.
double full_scale_signal(const DenseMatrix& f);

}  // namespace lwir::recon
