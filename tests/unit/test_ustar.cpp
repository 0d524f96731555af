#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/recon/scenes.h"
#include "common/recon/ustar.h"
#include "common/recon/ustar_scene_objective.h"
#include "common/ura/coded_aperture.h"

using namespace lwir;
using namespace lwir::recon;

namespace {

UstarModel random_model(const ura::CodedAperture& aperture, unsigned seed, int terms = 1,
                        double kernel_noise = 0) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> gain(0.5, 1.5), small(-0.05, 0.05);
  UstarModel model;
  model.width = aperture.width;
  model.height = aperture.height;
  model.terms = terms;
  const std::size_t n = model.size();
  // Term 0: the URA decoder (plus kernel_noise); further terms: independent random kernels.
  for (int m = 0; m < terms; ++m)
    for (std::size_t k = 0; k < n; ++k)
      model.decoder.push_back(m == 0 ? aperture.decoder[k] + kernel_noise * small(random)
                                     : 0.3 * small(random) / 0.05);
  for (std::size_t i = 0; i < terms * n; ++i) {
    model.alpha.push_back(gain(random));
    model.beta.push_back(gain(random));
  }
  for (std::size_t i = 0; i < n; ++i) {
    model.u.push_back(small(random));
    model.v.push_back(small(random));
  }
  return model;
}

// Dense sum_m alpha_m[i] g_m[(p - i) mod] beta_m[p] + u_i v_p, independently of the fitter.
std::vector<double> dense(const UstarModel& m) {
  const int w = m.width, h = m.height;
  const std::size_t n = m.size();
  std::vector<double> matrix(n * n);
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix)
      for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px) {
          const std::size_t i = std::size_t(iy) * w + ix, p = std::size_t(py) * w + px;
          const std::size_t k = std::size_t((py - iy + h) % h) * w + (px - ix + w) % w;
          double value = m.u[i] * m.v[p];
          for (int t = 0; t < m.terms; ++t)
            value += m.alpha[t * n + i] * m.decoder[t * n + k] * m.beta[t * n + p];
          matrix[i * n + p] = value;
        }
  return matrix;
}

double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double difference = 0, norm = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    difference += std::pow(a[k] - b[k], 2);
    norm += b[k] * b[k];
  }
  return std::sqrt(difference / norm);
}

}  // namespace

TEST_CASE("U* gradients match central finite differences", "[ustar]") {
  const auto aperture = ura::singer_ura(4, 7, 3);
  const auto [terms, fit_decoder] = GENERATE(table<int, bool>({{1, false}, {1, true}, {2, true}}));
  CAPTURE(terms, fit_decoder);
  const auto target = random_model(aperture, 1, terms, 0.1);
  const auto matrix = dense(target);
  std::vector<float> fstar(matrix.begin(), matrix.end());
  std::mt19937 random(9);
  std::normal_distribution<double> noise(0, 0.05);
  for (auto& value : fstar) value += float(noise(random));
  auto model = random_model(aperture, 2, terms, 0.1);
  // With the flat-field term as well: its gradient adds to the Frobenius one.
  FlatFieldTerm flat;
  for (std::size_t p = 0; p < model.size(); ++p) {
    flat.sensor.push_back(1.0 + 0.1 * double(p % 5));
    flat.target.push_back(0.5 - 0.05 * double(p % 3));
  }
  flat.weight = 0.7;
  const auto objective = [&](std::vector<double>* gradient) {
    return ustar_objective(model, fstar, gradient, fit_decoder) +
           flat_field_objective(model, flat, gradient, fit_decoder);
  };
  std::vector<double> gradient;
  objective(&gradient);
  const auto layout = ustar_layout(model, fit_decoder);
  REQUIRE(gradient.size() == layout.count());
  auto parameters = pack_ustar(model, layout);
  for (std::size_t index = 0; index < parameters.size(); index += 3) {
    const double saved = parameters[index], step = 1e-6;
    parameters[index] = saved + step;
    unpack_ustar(parameters.data(), layout, model);
    const double plus = objective(nullptr);
    parameters[index] = saved - step;
    unpack_ustar(parameters.data(), layout, model);
    const double minus = objective(nullptr);
    parameters[index] = saved;
    unpack_ustar(parameters.data(), layout, model);
    const double numeric = (plus - minus) / (2 * step);
    CAPTURE(index);
    REQUIRE(gradient[index] == Approx(numeric).epsilon(1e-5).margin(1e-8));
  }
}

TEST_CASE("the flat-field term by FFTs equals w |U* y - t|^2 with the dense U*", "[ustar]") {
  const auto aperture = ura::singer_ura(16, 21, 13);
  const auto [terms, fit_decoder] = GENERATE(table<int, bool>({{1, false}, {3, true}}));
  CAPTURE(terms, fit_decoder);
  const auto model = random_model(aperture, 4, terms, 0.2);
  const auto matrix = dense(model);
  const std::size_t n = model.size();
  FlatFieldTerm flat;
  for (std::size_t p = 0; p < n; ++p) {
    flat.sensor.push_back(1.0 + 0.3 * std::sin(double(p)));
    flat.target.push_back(0.2 * std::cos(0.7 * double(p)));
  }
  flat.weight = 1.7;
  double expected = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double e = -flat.target[i];
    for (std::size_t p = 0; p < n; ++p) e += matrix[i * n + p] * flat.sensor[p];
    expected += e * e;
  }
  CHECK(flat_field_objective(model, flat, nullptr, fit_decoder) ==
        Approx(flat.weight * expected).epsilon(1e-10));
}

TEST_CASE("the fit recovers an exact D1 U^-1 D2 + a b^T", "[ustar]") {
  const auto aperture = ura::singer_ura(16, 21, 13);
  const auto target = random_model(aperture, 3);
  const auto matrix = dense(target);
  const std::vector<float> fstar(matrix.begin(), matrix.end());
  UstarConfig config;
  config.fit_decoder = false;  // the paper's U*: G is the URA decoder
  config.max_iterations = 3000;
  UstarFitReport report;
  const auto model = fit_ustar(fstar, aperture, config, report);
  INFO("iterations " << report.iterations << ", evaluations " << report.evaluations
                     << ", relative error " << report.relative_error << ", stop "
                     << report.stop_reason);
  CHECK(report.relative_error < 1e-6);
  CHECK(report.objective < report.initial_objective);
  CHECK(relative_difference(dense(model), matrix) < 1e-6);
}

TEST_CASE("with a fitted decoder the fit recovers a perturbed kernel", "[ustar]") {
  // F* = D1 G D2 + a b^T where G's kernel is the URA decoder plus 5 % random noise: the fixed
  // decoder cannot reach it, the fitted one recovers it from the URA start.
  const auto aperture = ura::singer_ura(16, 21, 13);
  const auto target = random_model(aperture, 5, 1, 0.05);
  const auto matrix = dense(target);
  const std::vector<float> fstar(matrix.begin(), matrix.end());
  UstarConfig config;
  config.max_iterations = 3000;
  config.fit_decoder = false;
  UstarFitReport fixed_report;
  fit_ustar(fstar, aperture, config, fixed_report);
  config.fit_decoder = true;
  UstarFitReport report;
  const auto model = fit_ustar(fstar, aperture, config, report);
  INFO("fixed " << fixed_report.relative_error << ", fitted " << report.relative_error << " after "
                << report.iterations << " iterations, stop " << report.stop_reason);
  CHECK(fixed_report.relative_error > 1e-2);
  CHECK(report.relative_error < 1e-5);
  CHECK(relative_difference(dense(model), matrix) < 1e-5);
}

TEST_CASE("a two-term U* fits a two-term matrix better than one term", "[ustar]") {
  const auto aperture = ura::singer_ura(16, 21, 13);
  const auto target = random_model(aperture, 6, 2, 0.05);
  const auto matrix = dense(target);
  const std::vector<float> fstar(matrix.begin(), matrix.end());
  UstarConfig config;
  config.max_iterations = 3000;
  UstarFitReport one, two;
  fit_ustar(fstar, aperture, config, one);
  config.terms = 2;
  const auto model = fit_ustar(fstar, aperture, config, two);
  INFO("one term " << one.relative_error << ", two terms " << two.relative_error << " after "
                   << two.iterations << " iterations, stop " << two.stop_reason);
  CHECK(one.relative_error > 1e-2);
  CHECK(two.relative_error < 1e-4);
  CHECK(relative_difference(dense(model), matrix) < 1e-4);
}

TEST_CASE("the FFT U* operator equals the dense product, batched, two terms", "[ustar]") {
  const auto aperture = ura::singer_ura(25, 31, 21);
  const auto model = random_model(aperture, 4, 2, 0.1);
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

namespace {

// T random sensor images and targets on the model's grid (independent of the objective's code).
TrainingSet random_training_set(std::size_t n, std::size_t count, unsigned seed, double mean = 1.0,
                                double spread = 0.3) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0, 1);
  TrainingSet set;
  set.count = count;
  for (std::size_t k = 0; k < count * n; ++k) {
    set.sensor.push_back(mean + spread * normal(random));
    set.target.push_back(normal(random));
  }
  return set;
}

double dense_scene_objective(const UstarModel& model, const TrainingSet& set) {
  const auto matrix = dense(model);
  const std::size_t n = model.size();
  double value = 0;
  for (std::size_t t = 0; t < set.count; ++t)
    for (std::size_t i = 0; i < n; ++i) {
      double e = -set.target[t * n + i];
      for (std::size_t p = 0; p < n; ++p) e += matrix[i * n + p] * set.sensor[t * n + p];
      value += e * e;
    }
  return value / double(set.count);
}

// J with parameter `index` moved by `delta` (the model is restored afterwards).
double objective_moved(const UstarSceneObjective& objective, UstarModel& model,
                       const UstarLayout& layout, std::vector<double>& parameters,
                       std::size_t index, double delta) {
  const double saved = parameters[index];
  parameters[index] = saved + delta;
  unpack_ustar(parameters.data(), layout, model);
  const double value = objective.evaluate(model, nullptr, layout.fit_decoder);
  parameters[index] = saved;
  unpack_ustar(parameters.data(), layout, model);
  return value;
}

}  // namespace

TEST_CASE("the training-scene objective by paired FFTs equals the dense mean |U* y - t|^2",
          "[ustar]") {
  const auto aperture = ura::singer_ura(16, 21, 13);
  // An odd count: the last pair has an empty imaginary half.
  const auto [terms, count] = GENERATE(table<int, std::size_t>({{1, 7}, {3, 4}}));
  CAPTURE(terms, count);
  const auto model = random_model(aperture, 4, terms, 0.2);
  const auto set = random_training_set(model.size(), count, 5);
  const UstarSceneObjective objective(set, model.width, model.height, terms);
  CHECK(objective.evaluate(model, nullptr, true) ==
        Approx(dense_scene_objective(model, set)).epsilon(1e-10));
}

TEST_CASE("training-scene objective gradients match central finite differences", "[ustar]") {
  const auto aperture = ura::singer_ura(4, 7, 3);
  const auto [terms, fit_decoder] = GENERATE(table<int, bool>({{1, false}, {1, true}, {2, true}}));
  CAPTURE(terms, fit_decoder);
  auto model = random_model(aperture, 2, terms, 0.1);
  const auto set = random_training_set(model.size(), 5, 8);
  const UstarSceneObjective objective(set, model.width, model.height, terms);
  const auto layout = ustar_layout(model, fit_decoder);
  std::vector<double> gradient(layout.count(), 0.0);
  objective.evaluate(model, &gradient, fit_decoder);
  auto parameters = pack_ustar(model, layout);
  for (std::size_t index = 0; index < parameters.size(); index += 2) {
    const double step = 1e-6;
    const double plus = objective_moved(objective, model, layout, parameters, index, step);
    const double minus = objective_moved(objective, model, layout, parameters, index, -step);
    CAPTURE(index);
    REQUIRE(gradient[index] == Approx((plus - minus) / (2 * step)).epsilon(1e-5).margin(1e-8));
  }
}

TEST_CASE("the training-scene fit recovers a U* of the family from what it does to scenes",
          "[ustar]") {
  // Targets t = U_true y for T = 4n random images: U_true is the one exact minimiser (and Y Y^T
  // is well conditioned). The fit starts from another operator (initial_ustar of a perturbed
  // F*), so it has to find it.
  const auto aperture = ura::singer_ura(4, 7, 3);
  const auto truth = random_model(aperture, 3, 1, 0.05);
  const auto truth_matrix = dense(truth);
  const std::size_t n = truth.size();
  auto set = random_training_set(n, 4 * n, 6, 0.2, 1.0);
  for (std::size_t t = 0; t < set.count; ++t)
    for (std::size_t i = 0; i < n; ++i) {
      double value = 0;
      for (std::size_t p = 0; p < n; ++p) value += truth_matrix[i * n + p] * set.sensor[t * n + p];
      set.target[t * n + i] = value;
    }
  const auto start = dense(random_model(aperture, 11, 1, 0.05));
  const std::vector<float> fstar(start.begin(), start.end());
  UstarConfig config;
  config.objective = UstarObjective::scenes;
  config.max_iterations = 4000;
  const UstarSceneObjective objective(set, truth.width, truth.height, 1);
  UstarFitReport report;
  const auto model = fit_ustar(fstar, aperture, config, report, nullptr, &objective);
  INFO("iterations " << report.iterations << ", objective " << report.initial_objective << " -> "
                     << report.objective << ", stop " << report.stop_reason);
  CHECK(report.objective < 1e-8 * report.initial_objective);
  CHECK(relative_difference(dense(model), truth_matrix) < 1e-4);
}

TEST_CASE("training scenes: smooth fields span [0, 1], the other kinds alternate, seeded",
          "[ustar]") {
  const auto scenes = make_training_scenes(31, 21, 9, 42);
  REQUIRE(scenes.size() == 9);
  for (std::size_t t = 0; t < scenes.size(); ++t) {
    const auto [low, high] = std::minmax_element(scenes[t].values.begin(), scenes[t].values.end());
    CHECK(*low >= 0.0);
    CHECK(*high <= 1.0);
    if (t % 2 == 0) {
      CHECK(scenes[t].name == "smooth");
      CHECK(*low == 0.0);
      CHECK(*high == Approx(1.0));
    } else {
      CHECK(scenes[t].name != "smooth");
    }
  }
  CHECK(make_training_scenes(31, 21, 9, 42)[4].values == scenes[4].values);
  CHECK(make_training_scenes(31, 21, 9, 43)[4].values != scenes[4].values);
}

TEST_CASE("the training-scene curvature is J's second derivative in each parameter", "[ustar]") {
  // U* y is linear in every single parameter, so the Gauss-Newton diagonal is exact there.
  const auto aperture = ura::singer_ura(4, 7, 3);
  const auto [terms, fit_decoder] = GENERATE(table<int, bool>({{1, true}, {2, true}, {1, false}}));
  CAPTURE(terms, fit_decoder);
  auto model = random_model(aperture, 5, terms, 0.1);
  const auto set = random_training_set(model.size(), 5, 12);
  const UstarSceneObjective objective(set, model.width, model.height, terms);
  const auto curvature = objective.curvature(model, fit_decoder);
  const auto layout = ustar_layout(model, fit_decoder);
  REQUIRE(curvature.size() == layout.count());
  auto parameters = pack_ustar(model, layout);
  const double centre = objective.evaluate(model, nullptr, fit_decoder);
  for (std::size_t index = 0; index < parameters.size(); index += 3) {
    const double step = 1e-3;
    const double plus = objective_moved(objective, model, layout, parameters, index, step);
    const double minus = objective_moved(objective, model, layout, parameters, index, -step);
    CAPTURE(index);
    REQUIRE(curvature[index] ==
            Approx((plus - 2 * centre + minus) / (step * step)).epsilon(1e-5).margin(1e-8));
  }
}
