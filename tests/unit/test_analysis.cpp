// The study measures: slanted-edge MTF against closed-form blurred edges.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "common/analysis/slanted_edge_mtf.h"

using namespace lwir::analysis;

namespace {
// An edge 5 degrees off vertical blurred by a Gaussian of sigma pixels, each pixel integrated
// over its area (16 x 16 samples): the system MTF is exp(-2 pi^2 sigma^2 f^2) * sinc(f).
std::vector<double> blurred_edge(int width, int height, double sigma, double angle_deg) {
  std::vector<double> image(std::size_t(width) * height);
  const double slope = std::tan(angle_deg * std::numbers::pi / 180);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double sum = 0;
      for (int sy = 0; sy < 16; ++sy)
        for (int sx = 0; sx < 16; ++sx) {
          const double px = x - 0.5 + (sx + 0.5) / 16, py = y - 0.5 + (sy + 0.5) / 16;
          const double distance = px - (width / 2.0 + slope * (py - height / 2.0));
          sum += 0.5 * std::erfc(-distance / (sigma * std::sqrt(2.0)));
        }
      image[std::size_t(y) * width + x] = 0.2 + 0.6 * sum / 256;
    }
  return image;
}
double sinc(double x) {
  return x == 0 ? 1 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x);
}
}  // namespace

TEST_CASE("slanted-edge MTF matches a Gaussian-blurred, pixel-integrated edge", "[analysis]") {
  for (double sigma : {0.6, 1.0, 1.5}) {
    const auto image = blurred_edge(64, 64, sigma, 5);
    const auto curve = slanted_edge_mtf(image, 64, 64);
    CAPTURE(sigma);
    CHECK(curve.edge_angle_deg == Approx(5).margin(0.05));
    // The 1/4-pixel ESF bins add their own box, sinc(f / 4).
    for (std::size_t k = 0; k < curve.frequency.size(); ++k) {
      const double f = curve.frequency[k];
      if (f > 0.5) break;
      const double expected =
          std::exp(-2 * std::pow(std::numbers::pi * sigma * f, 2)) * sinc(f) * sinc(f / 4);
      CAPTURE(f);
      CHECK(curve.mtf[k] == Approx(expected).margin(0.005));
    }
    // MTF50 of exp(-2 pi^2 s^2 f^2) sinc(f): solve numerically for the reference.
    double low = 0, high = 1;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (low + high);
      const double value =
          std::exp(-2 * std::pow(std::numbers::pi * sigma * mid, 2)) * sinc(mid) * sinc(mid / 4);
      (value > 0.5 ? low : high) = mid;
    }
    CHECK(curve.mtf50 == Approx(low).epsilon(0.03));
  }
}

TEST_CASE("slanted-edge MTF: noise moves it little, a bad edge is refused", "[analysis]") {
  auto image = blurred_edge(64, 64, 1.0, 5);
  std::mt19937 random(1);
  std::normal_distribution<double> noise(0, 0.002);
  for (auto& value : image) value += noise(random);
  const auto noisy = slanted_edge_mtf(image, 64, 64);
  const auto clean = slanted_edge_mtf(blurred_edge(64, 64, 1.0, 5), 64, 64);
  CHECK(noisy.mtf50 == Approx(clean.mtf50).epsilon(0.05));
  CHECK_THROWS(slanted_edge_mtf(blurred_edge(64, 64, 1.0, 0), 64, 64));       // on the grid
  CHECK_THROWS(slanted_edge_mtf(std::vector<double>(64 * 64, 0.5), 64, 64));  // no edge
}

TEST_CASE("slanted-edge MTF: one patch size, one frequency grid wherever the edge lies",
          "[analysis]") {
  // Edges at different columns give ESFs of different extents; their curves must still share
  // the frequency grid so that noise draws of one patch can be averaged.
  auto shifted_edge = [](double column) {
    std::vector<double> image(13 * 16);
    const double slope = std::tan(5 * std::numbers::pi / 180);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 13; ++x)
        image[std::size_t(y) * 13 + x] =
            0.2 + 0.6 * 0.5 * std::erfc(-(x - column - slope * (y - 8)) / (1.2 * std::sqrt(2.0)));
    return image;
  };
  const auto centred = slanted_edge_mtf(shifted_edge(6.0), 13, 16);
  const auto off_centre = slanted_edge_mtf(shifted_edge(4.3), 13, 16);
  CHECK(centred.frequency == off_centre.frequency);
  CHECK(centred.mtf.size() == off_centre.mtf.size());
  CHECK(centred.mtf50 == Approx(off_centre.mtf50).epsilon(0.05));
}

#include "common/analysis/misalignment_study.h"

TEST_CASE("tolerance crossing", "[analysis]") {
  using lwir::analysis::first_crossing_below;
  CHECK(first_crossing_below({0, 1, 2, 3}, {1.0, 0.95, 0.85, 0.7}, 0.9) == Approx(1.5));
  CHECK(first_crossing_below({0, 1, 2}, {1.0, 0.99, 0.95}, 0.9) == 0);  // never reached
}
