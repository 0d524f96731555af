#include "common/recon/total_variation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "common/core/errors.h"

namespace lwir::recon {
namespace {

// The dual pair (p, q) of Beck and Teboulle: p the vertical differences (zero on the last row),
// q the horizontal ones (zero on the last column), both stored as full r x s images.
struct Dual {
  std::vector<double> p, q;
};

// L(p, q)_ij = p_ij + q_ij - p_i-1,j - q_i,j-1 (the negative divergence).
void apply_l(const Dual& d, int width, int height, std::vector<double>& out) {
  for (int i = 0; i < height; ++i)
    for (int j = 0; j < width; ++j) {
      const std::size_t k = std::size_t(i) * std::size_t(width) + std::size_t(j);
      double value = d.p[k] + d.q[k];
      if (i > 0) value -= d.p[k - std::size_t(width)];
      if (j > 0) value -= d.q[k - 1];
      out[k] = value;
    }
}

// L^T(x) = (x_ij - x_i+1,j, x_ij - x_i,j+1), zero past the border; added times `step` to `d`.
void add_lt(const std::vector<double>& x, int width, int height, double step, Dual& d) {
  for (int i = 0; i < height; ++i)
    for (int j = 0; j < width; ++j) {
      const std::size_t k = std::size_t(i) * std::size_t(width) + std::size_t(j);
      if (i + 1 < height) d.p[k] += step * (x[k] - x[k + std::size_t(width)]);
      if (j + 1 < width) d.q[k] += step * (x[k] - x[k + 1]);
    }
}

// Each (p_ij, q_ij) onto the unit disc (the isotropic TV's dual ball).
void project_dual(Dual& d) {
  for (std::size_t k = 0; k < d.p.size(); ++k) {
    const double norm = std::hypot(d.p[k], d.q[k]);
    if (norm > 1) {
      d.p[k] /= norm;
      d.q[k] /= norm;
    }
  }
}

// P_C(b - lambda L(p, q)).
void primal(const std::vector<double>& b, const Dual& d, int width, int height, double lambda,
            bool nonnegative, std::vector<double>& x) {
  apply_l(d, width, height, x);
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] = b[k] - lambda * x[k];
    if (nonnegative) x[k] = std::max(0.0, x[k]);
  }
}

}  // namespace

double total_variation(const std::vector<double>& image, int width, int height) {
  if (image.size() != std::size_t(width) * std::size_t(height))
    throw InternalError("total_variation: the image is not width x height");
  double sum = 0;
  for (int i = 0; i < height; ++i)
    for (int j = 0; j < width; ++j) {
      const std::size_t k = std::size_t(i) * std::size_t(width) + std::size_t(j);
      const double down = i + 1 < height ? image[k] - image[k + std::size_t(width)] : 0.0;
      const double right = j + 1 < width ? image[k] - image[k + 1] : 0.0;
      sum += std::hypot(down, right);
    }
  return sum;
}

TvProxResult tv_prox(const std::vector<double>& noisy, int width, int height, double lambda,
                     const TvProxOptions& options) {
  const std::size_t n = std::size_t(width) * std::size_t(height);
  if (noisy.size() != n) throw InternalError("tv_prox: the image is not width x height");
  TvProxResult result;
  result.image.resize(n);
  Dual p{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  if (lambda <= 0) {
    primal(noisy, p, width, height, 0.0, options.nonnegative, result.image);
    return result;
  }
  // Beck and Teboulle's FGP: the dual gradient is 1/(8 lambda)-Lipschitz (||L||^2 <= 8).
  Dual r = p, next = p;
  std::vector<double> x(n);
  double t = 1;
  const double step = 1 / (8 * lambda);
  for (result.iterations = 1; result.iterations <= options.max_iterations; ++result.iterations) {
    primal(noisy, r, width, height, lambda, options.nonnegative, x);
    next = r;
    add_lt(x, width, height, step, next);
    project_dual(next);
    const double t_next = (1 + std::sqrt(1 + 4 * t * t)) / 2;
    double change = 0, size = 0;
    for (std::size_t k = 0; k < n; ++k) {
      change = std::max({change, std::abs(next.p[k] - p.p[k]), std::abs(next.q[k] - p.q[k])});
      size = std::max({size, std::abs(next.p[k]), std::abs(next.q[k])});
      r.p[k] = next.p[k] + (t - 1) / t_next * (next.p[k] - p.p[k]);
      r.q[k] = next.q[k] + (t - 1) / t_next * (next.q[k] - p.q[k]);
    }
    std::swap(p, next);
    t = t_next;
    if (change <= options.tolerance * std::max(size, 1e-300)) break;
  }
  result.stopped_on_cap = result.iterations > options.max_iterations;
  result.iterations = std::min(result.iterations, options.max_iterations);
  primal(noisy, p, width, height, lambda, options.nonnegative, result.image);
  return result;
}

}  // namespace lwir::recon
