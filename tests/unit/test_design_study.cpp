// The design study's pieces against independent truth (a direct solve of the normal equations,
// the exact mean of F times ones, the direction grid); the stage end to end is in
// tests/stages/test_design_study_stage.cpp.
#include <fmt/format.h>

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "common/analysis/design_study.h"
#include "common/io/hdf5_file.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;

namespace {

// A random dense [patch][cells] column set, well conditioned (more cells than unknowns).
std::vector<float> random_columns(std::size_t cells, std::size_t patch, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  std::vector<float> columns(cells * patch);
  for (auto& value : columns) value = uniform(random);
  return columns;
}

}  // namespace

TEST_CASE("PatchTikhonov solves (F^T F + mu I) x = F^T y as a direct solve does", "[design]") {
  const std::size_t cells = 60, patch = 12;
  const auto columns = random_columns(cells, patch, 3);
  analysis::PatchTikhonov decoder(columns, cells, patch);
  std::vector<std::vector<double>> scenes;
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int t = 0; t < 6; ++t) {
    std::vector<double> scene(patch);
    for (auto& value : scene) value = uniform(random);
    scenes.push_back(scene);
  }
  std::vector<double> sweep;
  for (int i = 0; i < 25; ++i) sweep.push_back(1e-9 * std::pow(1e9, i / 24.0));
  const auto errors = decoder.choose_mu(scenes, 0.05, 11, sweep);
  REQUIRE(errors.size() == sweep.size());
  const double s2 = std::pow(decoder.largest_singular_value(), 2);
  // The chosen mu is the sweep's best, and neither end of it (noise against blur).
  const auto best = std::min_element(errors.begin(), errors.end()) - errors.begin();
  CHECK(decoder.mu() == Approx(sweep[std::size_t(best)] * s2));
  CHECK(errors.front() > errors[std::size_t(best)]);
  CHECK(errors.back() > errors[std::size_t(best)]);

  // Against Eigen's direct solve of the normal equations with that mu.
  const Eigen::Map<const Eigen::MatrixXf> f(columns.data(), Eigen::Index(cells),
                                            Eigen::Index(patch));
  const Eigen::MatrixXd fd = f.cast<double>();
  const Eigen::MatrixXd normal =
      fd.transpose() * fd +
      decoder.mu() * Eigen::MatrixXd::Identity(Eigen::Index(patch), Eigen::Index(patch));
  std::vector<double> y(cells);
  for (auto& value : y) value = uniform(random);
  const Eigen::VectorXd expected = normal.ldlt().solve(
      fd.transpose() * Eigen::Map<const Eigen::VectorXd>(y.data(), Eigen::Index(cells)));
  const auto x = decoder.reconstruct(y);
  for (std::size_t k = 0; k < patch; ++k)
    CHECK(x[k] == Approx(expected[Eigen::Index(k)]).epsilon(1e-9));
  // forward() is F_P x.
  const auto forward = decoder.forward(x);
  const Eigen::VectorXd direct =
      fd * Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(patch));
  for (std::size_t p = 0; p < cells; ++p) CHECK(forward[p] == Approx(direct[Eigen::Index(p)]));
}

TEST_CASE("PatchTikhonov's reconstructed noise: closed form and noise draws", "[design]") {
  // One column c: x = c^T y / (|c|^2 + mu), so std x = sigma |c| / (|c|^2 + mu).
  const std::size_t cells = 40;
  const auto column = random_columns(cells, 1, 13);
  analysis::PatchTikhonov single(column, cells, 1);
  const std::vector<std::vector<double>> scene = {{1.0}};
  single.choose_mu(scene, 0.3, 3, {0.05});
  double norm2 = 0;
  for (float value : column) norm2 += double(value) * value;
  CHECK(single.mu() == Approx(0.05 * norm2));
  CHECK(single.noise_std(0, 0.3) == Approx(0.3 * std::sqrt(norm2) / (norm2 + single.mu())));
  // A patch of 10: against the standard deviation over 20,000 draws of reconstructed noise
  // (its own error about 0.5 %).
  const std::size_t patch = 10;
  const auto columns = random_columns(cells, patch, 17);
  analysis::PatchTikhonov decoder(columns, cells, patch);
  decoder.choose_mu({std::vector<double>(patch, 0.5)}, 0.2, 5, {1e-3});
  std::mt19937_64 random(23);
  std::normal_distribution<double> normal(0.0, 0.2);
  std::vector<double> sum2(patch, 0.0);
  const int draws = 20000;
  for (int d = 0; d < draws; ++d) {
    std::vector<double> y(cells);
    for (auto& value : y) value = normal(random);
    const auto x = decoder.reconstruct(y);
    for (std::size_t k = 0; k < patch; ++k) sum2[k] += x[k] * x[k];
  }
  for (std::size_t k = 0; k < patch; ++k)
    CHECK(decoder.noise_std(k, 0.2) == Approx(std::sqrt(sum2[k] / draws)).epsilon(0.02));
}

TEST_CASE("The full-scale estimate is the exact mean row sum at stride 1", "[design]") {
  const std::size_t cells = 35, directions = 35;
  const auto columns = random_columns(cells, directions, 7);
  double total = 0;
  for (float value : columns) total += value;
  CHECK(analysis::estimated_full_scale_signal(columns, cells, directions, directions) ==
        Approx(total / double(cells)));
  // One cell's response: the exact row sum at stride 1.
  double row = 0;
  for (std::size_t j = 0; j < directions; ++j) row += columns[j * cells + 4];
  CHECK(analysis::estimated_cell_response(columns, cells, directions, directions, 4) ==
        Approx(row));
  // Stride k takes every k-th direction from k/2 on.
  CHECK(analysis::strided_directions(7, 5, 1).size() == 35);
  CHECK(analysis::strided_directions(7, 5, 3) == std::vector<std::uint64_t>{8, 11, 29, 32});
}

TEST_CASE("Grid points and predicted focal spots follow the direction grid", "[design]") {
  // 0 degrees: the centre cell; 45 degrees horizontal: tan = 1 over the tangent step.
  const auto centre = analysis::grid_point(0, "horizontal", 21, 13, 0.1, 0.1);
  CHECK(centre.inside);
  CHECK(centre.nearest == 6u * 21 + 10);
  const auto tilted = analysis::grid_point(26.565051177, "horizontal", 21, 13, 0.1, 0.1);
  CHECK(tilted.centre_x == Approx(10 + 5));  // tan = 0.5 = 5 steps
  const auto diagonal = analysis::grid_point(35.264389683, "diagonal", 21, 13, 0.1, 0.1);
  CHECK(diagonal.centre_x == Approx(10 + 5));  // tan = 1/sqrt(2) per axis
  CHECK(diagonal.centre_y == Approx(6 + 5));
  CHECK_FALSE(analysis::grid_point(60, "diagonal", 21, 13, 0.1, 0.1).inside);
  // An element focusing on-axis light at (0, 0) puts light of tangent (0.1, 0) at z * 0.1.
  // Cell pitch 51 um on an 11 x 5 sensor centred on the axis (cell i spans (i - 5.5) * 51 ..):
  // x = 100 um -> cell 7; x = 250 um -> cell 10; x = 350 um is off the sensor.
  const auto cells = analysis::predicted_spot_cells(
      {0.0, 0.0, 150.0, 0.0, 250.0, 0.0}, {0, 0, 1, 0, 0, 1, 0, 0, 1}, 1000, 51, 11, 5, 0.1, 0.0);
  CHECK(cells == std::vector<std::uint64_t>{2u * 11 + 7, 2u * 11 + 10});
}
