#pragma once
// Isotropic total variation of an r x s image (issue 39: the scene prior of the model-based
// decoder) and its proximal step, the TV denoising problem
//   prox(b) = argmin_x 1/2 ||x - b||^2 + lambda TV(x)   (x >= 0 when asked),
//   TV(x) = sum_ij sqrt((x_ij - x_i+1,j)^2 + (x_ij - x_i,j+1)^2)   (differences past the border 0),
// solved by the fast gradient projection on its dual (Beck and Teboulle, IEEE Trans. Image Proc.
// 18 (2009) 2419, "FGP", eq. 4.1 with the constraint set C of the non-negative images).
#include <vector>

namespace lwir::recon {

double total_variation(const std::vector<double>& image, int width, int height);

struct TvProxOptions {
  int max_iterations = 2000;
  // Stop when the dual iterate moves by less than this (relative, max norm) between iterations.
  double tolerance = 1e-9;
  bool nonnegative = false;
};

struct TvProxResult {
  std::vector<double> image;
  int iterations = 0;
  bool stopped_on_cap = false;  // max_iterations reached before the tolerance: said by the caller
};

TvProxResult tv_prox(const std::vector<double>& noisy, int width, int height, double lambda,
                     const TvProxOptions& options = {});

}  // namespace lwir::recon
