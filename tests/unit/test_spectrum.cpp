#include <catch2/catch.hpp>
#include <cmath>

#include "common/optics/spectrum.h"

using namespace lwir::optics;

TEST_CASE("Planck radiance at 309 K: relative values and Wien peak", "[spectrum]") {
  // Physics notes section 5: 0.95, 1, 0.88, 0.72 at 8, 10, 12, 14 um relative to 10 um.
  const double reference = planck_radiance(10, 309);
  CHECK(planck_radiance(8, 309) / reference == Approx(0.95).margin(0.006));
  CHECK(planck_radiance(12, 309) / reference == Approx(0.88).margin(0.006));
  CHECK(planck_radiance(14, 309) / reference == Approx(0.72).margin(0.006));
  // Wien's displacement law: peak at 2897.77 / T um (9.378 um).
  double peak = 0, best = 0;
  for (double lambda = 8.0; lambda < 11.0; lambda += 1e-4)
    if (planck_radiance(lambda, 309) > best) best = planck_radiance(lambda, 309), peak = lambda;
  CHECK(peak == Approx(2897.77 / 309).margin(2e-4));
  // Absolute: the Stefan-Boltzmann law, integral of pi L over all wavelengths = sigma T^4.
  double exitance = 0;
  for (double lambda = 0.5; lambda < 1000; lambda += 0.01)
    exitance += planck_radiance(lambda, 309) * 0.01;
  CHECK(std::numbers::pi * exitance == Approx(5.670374e-8 * std::pow(309.0, 4)).epsilon(1e-3));
}

TEST_CASE("the quarter-wave cavity model gives the notes' absorptance", "[spectrum]") {
  CHECK(cavity_absorptance(8, 2.5, 1) == Approx(0.96).margin(0.005));
  CHECK(cavity_absorptance(10, 2.5, 1) == Approx(1.00).margin(1e-12));
  CHECK(cavity_absorptance(12, 2.5, 1) == Approx(0.98).margin(0.005));
  CHECK(cavity_absorptance(14, 2.5, 1) == Approx(0.95).margin(0.01));
}

TEST_CASE("Gauss-Legendre rules integrate polynomials of degree 2n-1 exactly", "[spectrum]") {
  for (int n : {1, 2, 3, 5, 8}) {
    const auto rule = gauss_legendre(n);
    for (int degree = 0; degree <= 2 * n - 1; ++degree) {
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += rule.weights[i] * std::pow(rule.nodes[i], degree);
      const double exact = degree % 2 ? 0.0 : 2.0 / (degree + 1);
      REQUIRE(sum == Approx(exact).margin(1e-13));
    }
  }
}

TEST_CASE("spectral weights follow response x Planck and sum to one", "[spectrum]") {
  SpectrumConfig config;
  config.nodes = 6;
  const auto spectral = spectral_nodes(config);
  double total = 0;
  for (double w : spectral.weights) total += w;
  CHECK(total == Approx(1.0));
  CHECK(spectral.wavelengths_um.front() > 8);
  CHECK(spectral.wavelengths_um.back() < 14);
  // A flat table response gives weights proportional to GL weight x Planck only.
  config.response_wavelengths_um = {8, 14};
  config.response_values = {1, 1};
  const auto flat = spectral_nodes(config);
  const auto rule = gauss_legendre(6);
  const double ratio = flat.weights[0] / flat.weights[5];
  CHECK(ratio == Approx(rule.weights[0] * planck_radiance(flat.wavelengths_um[0], 309) /
                        (rule.weights[5] * planck_radiance(flat.wavelengths_um[5], 309))));
}
