#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>

#include "common/config/config_node.h"
#include "common/core/errors.h"
#include "common/recon/measurement.h"
#include "common/recon/scenes.h"
#include "common/recon/tikhonov.h"
#include "common/ura/coded_aperture.h"

using namespace lwir::recon;

namespace {

DenseMatrix random_matrix(std::size_t n, double diagonal, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  DenseMatrix f{n, n, std::vector<double>(n * n)};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      f.values[i * n + j] = normal(random) + (i == j ? diagonal : 0);
  return f;
}

Eigen::MatrixXd as_eigen(const DenseMatrix& f) {
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      f.values.data(), Eigen::Index(f.rows), Eigen::Index(f.columns));
}

// The ideal URA camera: F[p][i] = pattern[(p - i) mod n] (docs/conventions.md), dense.
DenseMatrix ideal_ura_matrix(const lwir::ura::CodedAperture& aperture) {
  const int w = aperture.width, h = aperture.height;
  const std::size_t n = std::size_t(w) * h;
  DenseMatrix f{n, n, std::vector<double>(n * n)};
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px)
      for (int iy = 0; iy < h; ++iy)
        for (int ix = 0; ix < w; ++ix)
          f.values[(std::size_t(py) * w + px) * n + std::size_t(iy) * w + ix] =
              aperture.pattern[std::size_t((py - iy + h) % h) * w + (px - ix + w) % w];
  return f;
}

}  // namespace

TEST_CASE("the SVD reconstructs F with orthogonal factors", "[tikhonov]") {
  const auto f = random_matrix(40, 0, 3);
  const auto svd = singular_value_decomposition(f);
  const Eigen::Map<const Eigen::Matrix<double, -1, -1, Eigen::RowMajor>> u(svd.u.data(), 40, 40);
  const Eigen::Map<const Eigen::Matrix<double, -1, -1, Eigen::RowMajor>> vt(svd.vt.data(), 40, 40);
  const Eigen::VectorXd s = Eigen::Map<const Eigen::VectorXd>(svd.s.data(), 40);
  CHECK((u * s.asDiagonal() * vt - as_eigen(f)).norm() < 1e-11 * as_eigen(f).norm());
  CHECK((u.transpose() * u - Eigen::MatrixXd::Identity(40, 40)).norm() < 1e-12);
  CHECK(std::is_sorted(svd.s.rbegin(), svd.s.rend()));
}

TEST_CASE("F* matches the normal-equations solve and inverts as mu -> 0", "[tikhonov]") {
  const auto f = random_matrix(30, 8, 5);
  const auto svd = singular_value_decomposition(f);
  const Eigen::MatrixXd fe = as_eigen(f);
  for (double mu : {0.5, 10.0}) {
    const auto fstar = tikhonov_inverse(svd, mu);
    // Direct: (F^T F + mu I)^-1 F^T.
    const Eigen::MatrixXd direct =
        (fe.transpose() * fe + mu * Eigen::MatrixXd::Identity(30, 30)).ldlt().solve(fe.transpose());
    double worst = 0;
    for (int j = 0; j < 30; ++j)
      for (int p = 0; p < 30; ++p)
        worst = std::max(worst, std::abs(fstar[j * 30 + p] - direct(j, p)));
    CHECK(worst < 1e-6 * direct.cwiseAbs().maxCoeff());
  }
  const auto inverse = tikhonov_inverse(svd, 1e-14);
  Eigen::MatrixXd product = Eigen::MatrixXd::Zero(30, 30);
  for (int j = 0; j < 30; ++j)
    for (int k = 0; k < 30; ++k)
      for (int p = 0; p < 30; ++p) product(j, k) += inverse[j * 30 + p] * fe(p, k);
  CHECK((product - Eigen::MatrixXd::Identity(30, 30)).cwiseAbs().maxCoeff() < 1e-5);
}

TEST_CASE("the mu sweep: exact recovery without noise, more damping with more noise",
          "[tikhonov]") {
  const auto aperture = lwir::ura::singer_ura(16, 21, 13);
  const auto f = ideal_ura_matrix(aperture);
  const auto svd = singular_value_decomposition(f);
  // |A(f)|^2 = k - lambda off DC: the ideal URA camera's singular values are sqrt(16) and k = 17.
  CHECK(svd.s.front() == Approx(17));
  CHECK(svd.s.back() == Approx(4));
  std::vector<std::vector<double>> scenes;
  for (const auto& scene : make_scenes(21, 13, 8, 2)) scenes.push_back(scene.values);
  std::vector<double> mu;
  for (int i = 0; i <= 40; ++i) mu.push_back(289 * std::pow(10.0, -12 + 0.3 * i));
  const auto clean = sweep_mu(svd, scenes, 0.0, 1, mu);
  CHECK(clean.error.front() < 1e-12);
  const auto argmin = [](const std::vector<double>& v) {
    return std::min_element(v.begin(), v.end()) - v.begin();
  };
  const auto low_noise = sweep_mu(svd, scenes, 0.01, 1, mu);
  const auto high_noise = sweep_mu(svd, scenes, 1.0, 1, mu);
  CHECK(mu[argmin(high_noise.error)] > 10 * mu[argmin(low_noise.error)]);
  CHECK(full_scale_signal(f) == Approx(17));
}

TEST_CASE("GCV lands near the error-optimal mu on an ill-posed blur", "[tikhonov]") {
  // A Gaussian blur of width 3 cells on 100 cells: singular values decay fast, as for F. (For the
  // ideal URA above the spectrum is flat and GCV is flat too.)
  const std::size_t n = 100;
  DenseMatrix blur{n, n, std::vector<double>(n * n)};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      blur.values[i * n + j] = std::exp(-0.5 * std::pow((double(i) - double(j)) / 3.0, 2));
  const auto svd = singular_value_decomposition(blur);
  std::vector<std::vector<double>> scenes;
  for (const auto& scene : make_scenes(10, 10, 8, 4)) scenes.push_back(scene.values);
  std::vector<double> mu;
  for (int i = 0; i <= 60; ++i) mu.push_back(std::pow(10.0, -10 + 0.2 * i));
  const auto sweep = sweep_mu(svd, scenes, 0.01, 3, mu);
  const auto argmin = [](const std::vector<double>& v) {
    return std::min_element(v.begin(), v.end()) - v.begin();
  };
  INFO("mu by error " << mu[argmin(sweep.error)] << ", by GCV " << mu[argmin(sweep.gcv)]);
  CHECK(std::abs(std::log10(mu[argmin(sweep.gcv)] / mu[argmin(sweep.error)])) < 1.5);
  CHECK(sweep.error[argmin(sweep.error)] < 0.5 * sweep.error.front());
}

TEST_CASE("noise rules: sigma relative to each camera's full scale, or one absolute sigma",
          "[tikhonov]") {
  nlohmann::json effective;
  const auto parse = [&](const nlohmann::json& section) {
    lwir::config::ConfigNode node(section, "noise", "run.json", effective);
    return lwir::recon::parse_noise_config(node);
  };
  // F = [[1, 2], [3, 4]]: the largest row sum, the full scale, is 7.
  const std::vector<float> f = {1, 2, 3, 4};
  const auto relative = parse({{"relative_sigma", 0.01}});
  CHECK(relative.model == lwir::recon::NoiseModel::relative);
  CHECK(lwir::recon::noise_sigma(relative, f, 2) == Approx(0.07));
  CHECK(relative.sigma_for(700) == Approx(7));  // grows with the camera's light
  const auto absolute = parse({{"model", "absolute"}, {"absolute_sigma", 0.5}});
  CHECK(lwir::recon::noise_sigma(absolute, f, 2) == 0.5);
  CHECK(absolute.sigma_for(700) == 0.5);  // the same for every camera
  // Each key belongs to one rule; an absolute rule needs its sigma.
  CHECK_THROWS_AS(parse({{"model", "absolute"}}), lwir::ConfigError);
  CHECK_THROWS_AS(parse({{"model", "absolute"}, {"absolute_sigma", 0.5}, {"relative_sigma", 0.01}}),
                  lwir::ConfigError);
  CHECK_THROWS_AS(parse({{"absolute_sigma", 0.5}}), lwir::ConfigError);
  CHECK_THROWS_AS(parse({{"model", "shot"}}), lwir::ConfigError);
}
