#include "common/recon/tikhonov.h"

#include <cblas.h>
#include <fmt/format.h>
#include <lapacke.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/core/errors.h"
#include "common/recon/measurement.h"
#include "common/recon/scenes.h"

namespace lwir::recon {

TikhonovConfig parse_tikhonov_config(config::ConfigNode& node) {
  TikhonovConfig config;
  config.mu_choice = node.get_string("mu_choice", {"error", "gcv", "fixed"}, "error");
  if (config.mu_choice == "fixed") {
    config.mu = node.get_number("mu", 0.0, 1e6);
  } else {
    node.reject_if_present("mu", "only used when tikhonov.mu_choice is \"fixed\"");
  }
  config.mu_relative_min = node.get_number("mu_relative_min", 1e-16, 1.0, 1e-9);
  config.mu_relative_max = node.get_number("mu_relative_max", 1e-16, 1e3, 1.0);
  if (config.mu_relative_max <= config.mu_relative_min)
    node.fail("mu_relative_max", "must exceed mu_relative_min");
  config.mu_points = static_cast<int>(node.get_int("mu_points", 2, 1000, 49));
  config.test_scenes = static_cast<int>(node.get_int("test_scenes", 1, 1000, 12));
  node.finish();
  return config;
}

SingularValueDecomposition singular_value_decomposition(DenseMatrix f) {
  if (f.rows != f.columns) throw InternalError("SVD: the matrix must be square");
  const std::size_t n = f.rows;
  SingularValueDecomposition svd;
  svd.n = n;
  std::vector<double>& a = f.values;  // destroyed by LAPACK
  svd.u.resize(n * n);
  svd.vt.resize(n * n);
  svd.s.resize(n);
  const lapack_int size = static_cast<lapack_int>(n);
  const lapack_int info = LAPACKE_dgesdd(LAPACK_ROW_MAJOR, 'S', size, size, a.data(), size,
                                         svd.s.data(), svd.u.data(), size, svd.vt.data(), size);
  if (info != 0) throw RuntimeError(fmt::format("LAPACK dgesdd failed (info {})", info));
  return svd;
}

double full_scale_signal(const DenseMatrix& f) {
  return largest_row_sum(f.values, f.rows, f.columns);
}

MuSweep sweep_mu(const SingularValueDecomposition& svd,
                 const std::vector<std::vector<double>>& scenes, double noise_sigma,
                 std::uint64_t seed, const std::vector<double>& mu_values) {
  const std::size_t n = svd.n;
  const int size = static_cast<int>(n);
  MuSweep sweep;
  sweep.mu = mu_values;
  sweep.error.assign(mu_values.size(), 0.0);
  sweep.gcv.assign(mu_values.size(), 0.0);
  std::vector<double> y(n), b(n), a(n), scaled(n);
  for (std::size_t t = 0; t < scenes.size(); ++t) {
    const auto& x = scenes[t];
    // a = V^T x; y = U diag(s) a + noise; b = U^T y. In these coordinates x_mu = V c with
    // c_i = s_i b_i / (s_i^2 + mu).
    cblas_dgemv(CblasRowMajor, CblasNoTrans, size, size, 1.0, svd.vt.data(), size, x.data(), 1, 0.0,
                a.data(), 1);
    for (std::size_t i = 0; i < n; ++i) scaled[i] = svd.s[i] * a[i];
    cblas_dgemv(CblasRowMajor, CblasNoTrans, size, size, 1.0, svd.u.data(), size, scaled.data(), 1,
                0.0, y.data(), 1);
    add_gaussian_noise(y.data(), n, noise_sigma, seed + t);
    cblas_dgemv(CblasRowMajor, CblasTrans, size, size, 1.0, svd.u.data(), size, y.data(), 1, 0.0,
                b.data(), 1);
    double norm_x = 0;
    for (double value : a) norm_x += value * value;
    for (std::size_t m = 0; m < mu_values.size(); ++m) {
      const double mu = mu_values[m];
      double error = 0, residual = 0, trace = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double s2 = svd.s[i] * svd.s[i];
        const double c = svd.s[i] * b[i] / (s2 + mu);
        error += (c - a[i]) * (c - a[i]);
        const double damping = mu / (s2 + mu);
        residual += damping * damping * b[i] * b[i];
        trace += s2 / (s2 + mu);
      }
      sweep.error[m] += error / std::max(norm_x, 1e-300) / double(scenes.size());
      const double dof = double(n) - trace;
      sweep.gcv[m] += residual / std::max(dof * dof, 1e-300) / double(scenes.size());
    }
  }
  return sweep;
}

std::vector<float> tikhonov_inverse(const SingularValueDecomposition& svd, double mu) {
  const std::size_t n = svd.n;
  const int size = static_cast<int>(n);
  // W = diag(s / (s^2 + mu)) V^T; F* = W^T U^T.
  std::vector<double> w = svd.vt;
  for (std::size_t i = 0; i < n; ++i) {
    const double filter = svd.s[i] / (svd.s[i] * svd.s[i] + mu);
    for (std::size_t j = 0; j < n; ++j) w[i * n + j] *= filter;
  }
  std::vector<double> inverse(n * n);
  cblas_dgemm(CblasRowMajor, CblasTrans, CblasTrans, size, size, size, 1.0, w.data(), size,
              svd.u.data(), size, 0.0, inverse.data(), size);
  return std::vector<float>(inverse.begin(), inverse.end());
}

}  // namespace lwir::recon
