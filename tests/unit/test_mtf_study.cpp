// The MTF-against-angle study on a camera whose MTF is known in closed form (F = a periodic
// Gaussian blur, U* = identity), and the design comparison's claim checks.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "common/analysis/mtf_comparison.h"
#include "common/analysis/mtf_study.h"

using namespace lwir::analysis;

namespace {

constexpr double pi = std::numbers::pi;

// F [n][n] of a periodic Gaussian blur of `sigma` cells on a width x height grid.
std::vector<float> gaussian_blur_matrix(int width, int height, double sigma) {
  const std::size_t n = std::size_t(width) * height;
  std::vector<float> f(n * n, 0.0f);
  for (int py = 0; py < height; ++py)
    for (int px = 0; px < width; ++px)
      for (int dy = -6; dy <= 6; ++dy)
        for (int dx = -6; dx <= 6; ++dx) {
          const int jx = (px + dx + width) % width, jy = (py + dy + height) % height;
          const double weight =
              std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma)) / (2 * pi * sigma * sigma);
          f[(std::size_t(py) * width + px) * n + std::size_t(jy) * width + jx] += float(weight);
        }
  return f;
}

// U* = identity: one term, alpha = beta = 1, a delta decoder, no rank-one term.
lwir::recon::UstarModel identity_ustar(int width, int height) {
  lwir::recon::UstarModel model;
  model.width = width;
  model.height = height;
  const std::size_t n = model.size();
  model.decoder.assign(n, 0.0);
  model.decoder[0] = 1.0;
  model.alpha.assign(n, 1.0);
  model.beta.assign(n, 1.0);
  model.u.assign(n, 0.0);
  model.v.assign(n, 0.0);
  return model;
}

// Root of exp(-2 pi^2 sigma^2 f^2) sinc(f) = 0.5: the blur times the target's pixel integration.
double closed_form_mtf50(double sigma) {
  double low = 0.01, high = 1.0;
  for (int k = 0; k < 60; ++k) {
    const double f = 0.5 * (low + high);
    const double value =
        std::exp(-2 * pi * pi * sigma * sigma * f * f) * std::sin(pi * f) / (pi * f);
    (value > 0.5 ? low : high) = f;
  }
  return 0.5 * (low + high);
}

}  // namespace

TEST_CASE("MTF study: a Gaussian-blur camera gives the closed-form MTF50 at every angle",
          "[analysis][mtf]") {
  const int width = 60, height = 44;
  const double sigma = 1.2;
  const auto f = gaussian_blur_matrix(width, height, sigma);
  const auto ustar = identity_ustar(width, height);
  const auto decoder = lwir::recon::Reconstructor::ustar(ustar, 1);
  MtfCamera camera;
  camera.measurement = lwir::recon::SimulatedCamera(f, width, height, /*noise_sigma=*/0);
  camera.tangent_step_x = camera.tangent_step_y = 0.04;
  camera.decoder = &decoder;
  MtfStudyConfig config;
  config.repeats = 2;
  const auto points = mtf_against_angle(camera, config);
  REQUIRE(points.size() == 10);
  const double expected = closed_form_mtf50(sigma);
  int measured = 0;
  for (const auto& point : points) {
    INFO(point.direction << " " << point.angle_deg << " deg: " << to_string(point.status) << " "
                         << point.reason);
    // The edge centre lies on the direction of the incidence angle.
    const double tangent = std::tan(point.angle_deg * pi / 180);
    const bool diagonal = point.direction == "diagonal";
    CHECK(point.centre_x - 29.5 ==
          Approx((diagonal ? tangent / std::sqrt(2.0) : tangent) / 0.04).margin(1e-9));
    if (point.direction == "diagonal" && point.angle_deg >= 42) {
      // 42 deg diagonal: 16 rows around row 37.4 of 44 do not fit.
      CHECK(point.status == MtfStatus::outside_field_of_view);
      CHECK(point.reason.find("does not fit") != std::string::npos);
      continue;
    }
    REQUIRE(point.status == MtfStatus::measured);
    ++measured;
    CHECK(point.curve.mtf50 == Approx(expected).epsilon(0.03));
    // A cell's angular width along x on the horizontal line: step cos^2(theta).
    if (!diagonal)
      CHECK(point.degrees_per_cell ==
            Approx(0.04 * std::pow(std::cos(point.angle_deg * pi / 180), 2) * 180 / pi)
                .epsilon(1e-3));
    CHECK(point.mtf50_cycles_per_degree() == Approx(point.curve.mtf50 / point.degrees_per_cell));
    CHECK(point.reconstruction.size() == std::size_t(width) * height);
  }
  CHECK(measured == 9);
}

TEST_CASE("MTF study: noise spreads the draws, a flat scene is refused", "[analysis][mtf]") {
  const int width = 60, height = 44;
  const auto f = gaussian_blur_matrix(width, height, 1.0);
  const auto ustar = identity_ustar(width, height);
  const auto decoder = lwir::recon::Reconstructor::ustar(ustar, 1);
  MtfCamera camera{lwir::recon::SimulatedCamera(f, width, height, 0.02, 7), 0.04, 0.04, &decoder};
  MtfStudyConfig config;
  config.angles_deg = {0};
  config.directions = {"horizontal"};
  config.repeats = 6;
  const auto noisy = mtf_against_angle(camera, config);
  REQUIRE(noisy.front().status == MtfStatus::measured);
  CHECK(noisy.front().mtf50_std > 0.001);
  CHECK(noisy.front().curve.mtf50 == Approx(closed_form_mtf50(1.0)).epsilon(0.15));
  // A camera that reconstructs nothing (alpha = 0): every row is flat, there is no edge.
  auto blind = identity_ustar(width, height);
  blind.alpha.assign(blind.size(), 0.0);
  const auto blind_decoder = lwir::recon::Reconstructor::ustar(blind, 1);
  camera.decoder = &blind_decoder;
  camera.measurement = lwir::recon::SimulatedCamera(f, width, height, /*noise_sigma=*/0);
  const auto flat = mtf_against_angle(camera, config);
  CHECK(flat.front().status == MtfStatus::no_edge);
  CHECK(flat.front().reason.find("noise draw 1 of 6") != std::string::npos);
}

TEST_CASE("MTF comparison: the paper's claims on hand-made tables", "[analysis][mtf]") {
  auto design = [](std::string kind, std::vector<double> per_cell, double degrees_per_cell) {
    DesignResult result{std::move(kind), "run", {}};
    const double angles[] = {0, 12, 24, 36, 42};
    for (std::size_t k = 0; k < per_cell.size(); ++k)
      result.points.push_back(
          {"horizontal", angles[k], per_cell[k] > 0, per_cell[k], per_cell[k] / degrees_per_cell});
    return result;
  };
  MtfComparisonConfig config;
  // Tuned: 0.30 .. 0.40 (max/min 1.33); untuned falls off at large angles; MURA measures only
  // to 12 deg (0 = outside its field) and has finer cells (0.5 deg per cell vs 1).
  const auto tuned = design("fzp", {0.40, 0.38, 0.36, 0.33, 0.30}, 1.0);
  const auto untuned = design("fzp-untuned", {0.40, 0.37, 0.30, 0.20, 0.12}, 1.0);
  const auto mura = design("mura", {0.15, 0.12, 0, 0, 0}, 0.5);
  const auto claims = check_paper_claims({tuned, untuned, mura}, config);
  REQUIRE(claims.size() == 4);
  CHECK(claims[0].verdict == "holds");
  CHECK(claims[0].evidence.find("max/min 1.33") != std::string::npos);
  CHECK(claims[1].verdict == "holds");  // 0.40 vs 0.30 and 0.38 vs 0.24 cycles/deg
  CHECK(claims[1].evidence.find("wins 2 of 2") != std::string::npos);
  CHECK(claims[2].verdict == "not evaluated");  // no lens camera
  CHECK(claims[3].verdict == "holds");          // 36 and 42 deg
  CHECK(claims[3].evidence.find("wins 2 of 2") != std::string::npos);

  // A MURA with 0.1 deg cells wins on angular resolution; a flat-out tuned mask is not uniform.
  const auto fine_mura = design("mura", {0.15, 0.12, 0, 0, 0}, 0.1);
  const auto steep = design("fzp", {0.40, 0.35, 0.30, 0.25, 0.20}, 1.0);
  const auto failing = check_paper_claims({steep, untuned, fine_mura}, config);
  CHECK(failing[0].verdict == "fails");  // max/min 2
  CHECK(failing[1].verdict == "fails");
  CHECK(failing[1].evidence.find("(loses)") != std::string::npos);
  CHECK(failing[3].verdict == "holds");  // 0.25 > 0.20, 0.20 > 0.12

  // A point whose MTF50 varies by more than 20 % over the noise draws is named and left out.
  auto noisy = design("fzp", {0.60, 0.38, 0.36, 0.33, 0.30}, 1.0);
  noisy.points[0].spread_cycles_per_cell = 0.15;
  const auto with_noisy = check_paper_claims({noisy, untuned, mura}, config);
  CHECK(with_noisy[0].verdict == "holds");  // 0.30 .. 0.38 without the 0.60
  CHECK(with_noisy[0].evidence.find("over 4 of 5 points") != std::string::npos);
  CHECK(with_noisy[0].evidence.find("left out as noisy: fzp horizontal 0 deg (MTF50 0.600 +- "
                                    "0.150)") != std::string::npos);
  CHECK(with_noisy[1].evidence.find("wins 1 of 1") != std::string::npos);

  const auto alone = check_paper_claims({untuned}, config);
  for (const auto& claim : alone) CHECK(claim.verdict == "not evaluated");

  // The lens camera (0.1 deg per cell) sees to 12 deg; beyond it the tuned mask is compared where
  // both measure (24 deg: 0.36 vs 0.25 cycles/deg) and named where only it sees (36, 42 deg).
  auto lens = design("fresnel-lens (HDPE profile)", {0.070, 0.060, 0.025, 0, 0}, 0.1);
  lens.decoder = lwir::recon::DecoderKind::direct;
  lens.points[3].outside_field = lens.points[4].outside_field = true;
  const auto with_lens = check_paper_claims({tuned, untuned, mura, lens}, config);
  CHECK(with_lens[2].verdict == "holds");
  CHECK(with_lens[2].evidence.find("wins 1 of 1") != std::string::npos);
  CHECK(with_lens[2].evidence.find("seen only by the tuned mask: horizontal 36 deg, horizontal "
                                   "42 deg") != std::string::npos);
  auto sharp_lens = lens;
  sharp_lens.points[2].cycles_per_degree = 2.0;
  CHECK(check_paper_claims({tuned, sharp_lens}, config)[2].verdict == "fails");

  // Per decoder: the claims once for U* and once for F*, the lens in both.
  auto tuned_fstar = tuned;
  tuned_fstar.decoder = lwir::recon::DecoderKind::fstar;
  const auto per_decoder = check_paper_claims_per_decoder({tuned, tuned_fstar, lens}, config);
  REQUIRE(per_decoder.size() == 8);
  CHECK(per_decoder[2].claim.rfind("U*: ", 0) == 0);
  CHECK(per_decoder[6].claim.rfind("F*: ", 0) == 0);
  CHECK(per_decoder[2].verdict == "holds");
  CHECK(per_decoder[6].verdict == "holds");
}

namespace {

// Band radiance of a flat response over [8, 14] um by a 20,000-step midpoint rule on Planck's
// law written out here (c1 = 2 h c^2, c2 = h c / k), independent of optics/spectrum.
double flat_band_radiance(double temperature_k) {
  constexpr double h = 6.62607015e-34, c = 299792458, k = 1.380649e-23;
  const int steps = 20000;
  double sum = 0;
  for (int i = 0; i < steps; ++i) {
    const double lambda = (8 + 6 * (i + 0.5) / steps) * 1e-6;
    sum += 2 * h * c * c / std::pow(lambda, 5) / std::expm1(h * c / (lambda * k * temperature_k));
  }
  return sum * 6e-6 / steps;
}

}  // namespace

TEST_CASE(
    "MTF study: edges in kelvin take their levels from the band integral, and a linear "
    "camera without noise gives one MTF at every contrast",
    "[analysis][mtf][radiometry]") {
  lwir::optics::SpectrumConfig spectrum;
  spectrum.response_wavelengths_um = {8, 14};
  spectrum.response_values = {1, 1};
  lwir::recon::NoiseConfig noise;
  noise.model = lwir::recon::NoiseModel::netd;
  MtfStudyConfig config;  // netd and no edges given: 5 K and 1 K on 293 K
  const auto edges = mtf_edges(config, noise, spectrum);
  REQUIRE(edges.size() == 2);
  const double unit = flat_band_radiance(313) - flat_band_radiance(293);
  for (const auto& edge : edges) {
    CHECK(edge.background_k == 293);
    CHECK(edge.cold_level == Approx(0).margin(1e-12));
    CHECK(edge.hot_level ==
          Approx((flat_band_radiance(293 + edge.contrast_k) - flat_band_radiance(293)) / unit)
              .epsilon(1e-6));
  }
  CHECK(edges[0].contrast_k == 5);
  CHECK(edges[1].contrast_k == 1);
  // Band radiance is convex in T here: the first 5 K of the 20 K unit are less than a quarter.
  CHECK(edges[0].hot_level < 0.25);
  CHECK(edges[0].hot_level > 0.2);
  CHECK(edges[0].label() == "5 K");

  // Scene levels given in the config are kept under netd too (no silent override).
  MtfStudyConfig levels_given;
  levels_given.scene_levels_given = true;
  const auto kept = mtf_edges(levels_given, noise, spectrum);
  REQUIRE(kept.size() == 1);
  CHECK(kept[0].contrast_k == 0);
  CHECK(kept[0].cold_level == 0.2);
  // The relative rule keeps the scene levels unless kelvin edges are asked for.
  noise.model = lwir::recon::NoiseModel::relative;
  const auto scene_edges = mtf_edges(config, noise, spectrum);
  REQUIRE(scene_edges.size() == 1);
  CHECK(scene_edges[0].contrast_k == 0);
  CHECK(scene_edges[0].hot_level == 0.8);
  config.edge_contrasts_k = {2};
  config.edge_background_k = 303;
  config.kelvin_edges_given = true;
  const auto given = mtf_edges(config, noise, spectrum);
  REQUIRE(given.size() == 1);
  CHECK(given[0].cold_level ==
        Approx((flat_band_radiance(303) - flat_band_radiance(293)) / unit).epsilon(1e-6));

  // Noiseless and linear: the edge's MTF does not depend on its contrast.
  const int width = 60, height = 44;
  const auto f = gaussian_blur_matrix(width, height, 1.2);
  const auto decoder = lwir::recon::Reconstructor::ustar(identity_ustar(width, height), 1);
  MtfCamera camera;
  camera.measurement = lwir::recon::SimulatedCamera(f, width, height, 0);
  camera.tangent_step_x = camera.tangent_step_y = 0.04;
  camera.decoder = &decoder;
  MtfStudyConfig one_angle;
  one_angle.angles_deg = {12};
  one_angle.directions = {"horizontal"};
  one_angle.repeats = 1;
  const auto five = mtf_against_angle(camera, with_edge(one_angle, edges[0]));
  const auto one = mtf_against_angle(camera, with_edge(one_angle, edges[1]));
  REQUIRE(five.front().status == MtfStatus::measured);
  REQUIRE(one.front().status == MtfStatus::measured);
  CHECK(one.front().curve.mtf50 == Approx(five.front().curve.mtf50).epsilon(1e-6));
  CHECK(five.front().curve.mtf50 == Approx(closed_form_mtf50(1.2)).epsilon(0.03));
}

TEST_CASE("MTF study: an edge is given in kelvin or in scene levels, not both", "[analysis][mtf]") {
  nlohmann::json effective;
  const nlohmann::json both_json{{"edge_contrasts_k", {5}}, {"hot_level", 0.9}};
  lwir::config::ConfigNode both(both_json, "mtf", "test.json", effective);
  CHECK_THROWS_WITH(parse_mtf_config(both),
                    Catch::Contains("edge_contrasts_k") && Catch::Contains("not both"));
  const nlohmann::json kelvin_json{{"edge_contrasts_k", {5, 1}}, {"edge_background_k", 300}};
  lwir::config::ConfigNode kelvin(kelvin_json, "mtf", "test.json", effective);
  const auto config = parse_mtf_config(kelvin);
  CHECK(config.kelvin_edges_given);
  CHECK(config.edge_contrasts_k == std::vector<double>{5, 1});
  CHECK(config.edge_background_k == 300);
}
