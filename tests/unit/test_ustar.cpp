#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/recon/ustar.h"
#include "common/ura/coded_aperture.h"

using namespace lwir;
using namespace lwir::recon;

namespace {

UstarModel random_model(const ura::CodedAperture& aperture, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> gain(0.5, 1.5), small(-0.05, 0.05);
  UstarModel model;
  model.width = aperture.width;
  model.height = aperture.height;
  model.decoder = aperture.decoder;
  const std::size_t n = model.size();
  for (std::size_t i = 0; i < n; ++i) {
    model.alpha.push_back(gain(random));
    model.beta.push_back(gain(random));
    model.u.push_back(small(random));
    model.v.push_back(small(random));
  }
  return model;
}

// Dense alpha_i G_ip beta_p + u_i v_p with G_ip = g[(p - i) mod], independently of the fitter.
std::vector<double> dense(const UstarModel& m) {
  const int w = m.width, h = m.height;
  const std::size_t n = m.size();
  std::vector<double> matrix(n * n);
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix)
      for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px) {
          const std::size_t i = std::size_t(iy) * w + ix, p = std::size_t(py) * w + px;
          const double g = m.decoder[std::size_t((py - iy + h) % h) * w + (px - ix + w) % w];
          matrix[i * n + p] = m.alpha[i] * g * m.beta[p] + m.u[i] * m.v[p];
        }
  return matrix;
}

}  // namespace

TEST_CASE("U* gradients match central finite differences", "[ustar]") {
  const auto aperture = ura::singer_ura(4, 7, 3);
  const auto target = random_model(aperture, 1);
  const auto matrix = dense(target);
  std::vector<float> fstar(matrix.begin(), matrix.end());
  std::mt19937 random(9);
  std::normal_distribution<double> noise(0, 0.05);
  for (auto& value : fstar) value += float(noise(random));
  auto model = random_model(aperture, 2);
  // With the flat-field term as well: its gradient adds to the Frobenius one.
  FlatFieldTerm flat;
  for (std::size_t p = 0; p < model.size(); ++p) {
    flat.sensor.push_back(1.0 + 0.1 * double(p % 5));
    flat.target.push_back(0.5 - 0.05 * double(p % 3));
  }
  flat.weight = 0.7;
  const auto objective = [&](std::vector<double>* gradient) {
    return ustar_objective(model, fstar, gradient) + flat_field_objective(model, flat, gradient);
  };
  std::vector<double> gradient;
  objective(&gradient);
  const std::size_t n = model.size();
  std::vector<double>* blocks[] = {&model.alpha, &model.beta, &model.u, &model.v};
  for (int block = 0; block < 4; ++block)
    for (std::size_t i = 0; i < n; i += 5) {
      auto& parameter = (*blocks[block])[i];
      const double saved = parameter, step = 1e-6;
      parameter = saved + step;
      const double plus = objective(nullptr);
      parameter = saved - step;
      const double minus = objective(nullptr);
      parameter = saved;
      const double numeric = (plus - minus) / (2 * step);
      REQUIRE(gradient[block * n + i] == Approx(numeric).epsilon(1e-5).margin(1e-8));
    }
}

TEST_CASE("the fit recovers an exact D1 U^-1 D2 + a b^T", "[ustar]") {
  const auto aperture = ura::singer_ura(16, 21, 13);
  const auto target = random_model(aperture, 3);
  const auto matrix = dense(target);
  const std::vector<float> fstar(matrix.begin(), matrix.end());
  UstarConfig config;
  config.max_iterations = 3000;
  UstarFitReport report;
  const auto model = fit_ustar(fstar, aperture, config, report);
  INFO("iterations " << report.iterations << ", evaluations " << report.evaluations
                     << ", relative error " << report.relative_error << ", stop "
                     << report.stop_reason);
  CHECK(report.relative_error < 1e-6);
  CHECK(report.objective < report.initial_objective);
  const auto fitted = dense(model);
  double difference = 0, norm = 0;
  for (std::size_t k = 0; k < fitted.size(); ++k) {
    difference += std::pow(fitted[k] - matrix[k], 2);
    norm += matrix[k] * matrix[k];
  }
  CHECK(std::sqrt(difference / norm) < 1e-6);
}

TEST_CASE("the FFT U* operator equals the dense product, batched", "[ustar]") {
  const auto aperture = ura::singer_ura(25, 31, 21);
  const auto model = random_model(aperture, 4);
  const auto matrix = dense(model);
  const std::size_t n = model.size();
  const int batch = 3;
  std::mt19937 random(5);
  std::uniform_real_distribution<float> unit(0, 1);
  std::vector<float> sensor(batch * n), scene(batch * n);
  for (auto& value : sensor) value = unit(random);
  const UstarOperator op(model, 4);
  op.apply(sensor.data(), scene.data(), batch);
  for (int b = 0; b < batch; ++b)
    for (std::size_t i = 0; i < n; ++i) {
      double expected = 0;
      for (std::size_t p = 0; p < n; ++p) expected += matrix[i * n + p] * sensor[b * n + p];
      REQUIRE(scene[b * n + i] == Approx(expected).margin(1e-5));
    }
}
