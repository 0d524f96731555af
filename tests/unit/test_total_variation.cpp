// The isotropic TV and its proximal step (recon/total_variation.h) against closed forms: the TV
// of small images by hand, the 1-D TV denoising of a two-level step (Strong and Chan's solution:
// each level moves towards the other by lambda over its length), the constant mean at a large
// weight, the non-negative constraint, and the optimality of a 2-D solution against perturbations.
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <random>

#include "common/recon/total_variation.h"

using lwir::recon::total_variation;
using lwir::recon::tv_prox;
using lwir::recon::TvProxOptions;

namespace {

double objective(const std::vector<double>& x, const std::vector<double>& b, int w, int h,
                 double lambda) {
  double sum = 0;
  for (std::size_t k = 0; k < x.size(); ++k) sum += 0.5 * (x[k] - b[k]) * (x[k] - b[k]);
  return sum + lambda * total_variation(x, w, h);
}

}  // namespace

TEST_CASE("total variation of small images, by hand", "[tv]") {
  CHECK(total_variation({0, 1, 0, 1}, 2, 2) == Approx(2.0));
  std::vector<double> dot(9, 0.0);
  dot[4] = 1;  // one bright pixel in the middle of 3 x 3
  CHECK(total_variation(dot, 3, 3) == Approx(2 + std::sqrt(2.0)));
  CHECK(total_variation(std::vector<double>(12, 0.7), 4, 3) == Approx(0.0).margin(1e-15));
}

TEST_CASE("TV prox of a 1-D step: each level moves by lambda over its length", "[tv]") {
  // b = 0.2 on 4 samples, 1.0 on 6; lambda 0.3 < (b - a) / (1/4 + 1/6): the step stays, its
  // levels 0.2 + 0.3/4 = 0.275 and 1.0 - 0.3/6 = 0.95.
  std::vector<double> b(10, 1.0);
  std::fill(b.begin(), b.begin() + 4, 0.2);
  const auto result = tv_prox(b, 10, 1, 0.3);
  REQUIRE_FALSE(result.stopped_on_cap);
  for (int k = 0; k < 10; ++k) CHECK(result.image[k] == Approx(k < 4 ? 0.275 : 0.95).margin(1e-7));
  // Past (b - a) / (1/4 + 1/6) = 4.8 the step is gone: the mean of b everywhere.
  const auto flat = tv_prox(b, 10, 1, 6.0);
  const double mean = (4 * 0.2 + 6 * 1.0) / 10;
  for (double value : flat.image) CHECK(value == Approx(mean).margin(1e-6));
}

TEST_CASE("TV prox: a large weight gives the image's mean, lambda 0 the image itself", "[tv]") {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<double> b(20);
  for (auto& value : b) value = uniform(random);
  const double mean = std::accumulate(b.begin(), b.end(), 0.0) / 20;
  TvProxOptions options;
  options.max_iterations = 20000;
  const auto result = tv_prox(b, 5, 4, 50.0, options);
  for (double value : result.image) CHECK(value == Approx(mean).margin(1e-5));
  CHECK(tv_prox(b, 5, 4, 0.0).image == b);
}

TEST_CASE("TV prox with x >= 0: the level that would go below zero stops at zero", "[tv]") {
  // b = -0.5 on 4 samples, 1 on 6, lambda 0.3: unconstrained -0.425 and 0.95; with x >= 0 the
  // KKT point is 0 and 0.95 (the lower level's optimum is below its bound).
  std::vector<double> b(10, 1.0);
  std::fill(b.begin(), b.begin() + 4, -0.5);
  TvProxOptions options;
  options.nonnegative = true;
  const auto result = tv_prox(b, 10, 1, 0.3, options);
  for (int k = 0; k < 10; ++k) CHECK(result.image[k] == Approx(k < 4 ? 0.0 : 0.95).margin(1e-7));
}

TEST_CASE("TV prox in 2-D: no perturbation lowers the objective", "[tv]") {
  const int w = 6, h = 5;
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal(0, 0.2);
  std::vector<double> b(std::size_t(w * h));
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) b[std::size_t(i * w + j)] = (j >= 3 ? 1.0 : 0.0) + normal(random);
  const double lambda = 0.25;
  const auto result = tv_prox(b, w, h, lambda);
  REQUIRE_FALSE(result.stopped_on_cap);
  const double best = objective(result.image, b, w, h, lambda);
  CHECK(best < objective(b, b, w, h, lambda));
  for (int trial = 0; trial < 200; ++trial) {
    auto x = result.image;
    for (auto& value : x) value += 1e-3 * normal(random);
    CHECK(objective(x, b, w, h, lambda) >= best - 1e-9);
  }
}
