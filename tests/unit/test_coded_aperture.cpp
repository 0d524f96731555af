#include <catch2/catch.hpp>

#include "common/core/errors.h"
#include "common/ura/coded_aperture.h"

using namespace lwir::ura;

namespace {

// Periodic 2-D autocorrelation of the 0/1 pattern at shift (tx, ty), by direct summation.
int autocorrelation(const CodedAperture& a, int tx, int ty) {
  int sum = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      sum += a.pattern[y * a.width + x] *
             a.pattern[((y + ty) % a.height) * a.width + (x + tx) % a.width];
  return sum;
}

}  // namespace

TEST_CASE("coprime shapes and the nearest-aspect choice", "[coded_aperture]") {
  const auto shapes = coprime_shapes(11557);
  // 11557 = 7 * 13 * 127.
  CHECK(shapes == std::vector<std::pair<int, int>>{
                      {7, 1651}, {13, 889}, {91, 127}, {127, 91}, {889, 13}, {1651, 7}});
  CHECK(coprime_shape_nearest_aspect(11557, 4.0 / 3.0) == std::pair<int, int>{127, 91});
  CHECK(coprime_shape_nearest_aspect(11557, 0.7) == std::pair<int, int>{91, 127});
  CHECK(coprime_shape_nearest_aspect(651, 1.4) == std::pair<int, int>{31, 21});
  for (std::uint64_t prime_power_v : {7, 13, 31, 757, 121}) {
    INFO("v = " << prime_power_v);
    CHECK(coprime_shapes(prime_power_v).empty());
    CHECK_THROWS_AS(coprime_shape_nearest_aspect(prime_power_v, 1.0), lwir::InternalError);
  }
  CHECK(coprime_shapes(36).size() == 2);  // 4x9, 9x4 (not 2x18, 3x12, 6x6)
}

TEST_CASE("CRT folding keeps the difference property in 2-D", "[coded_aperture]") {
  for (auto [q, width, height] : std::vector<std::tuple<int, int, int>>{
           {4, 7, 3}, {16, 21, 13}, {25, 31, 21}, {49, 57, 43}, {107, 127, 91}}) {
    INFO("q = " << q << ", " << width << "x" << height);
    const auto aperture = singer_ura(q, width, height);
    CHECK(aperture.open_cells() == std::size_t(q + 1));
    // (k - lambda) delta + lambda with k = q + 1, lambda = 1.
    for (int ty = 0; ty < height; ++ty)
      for (int tx = 0; tx < width; ++tx) {
        const int expected = (tx == 0 && ty == 0) ? q + 1 : 1;
        if (autocorrelation(aperture, tx, ty) != expected) {
          FAIL("shift (" << tx << ", " << ty << "): " << autocorrelation(aperture, tx, ty));
        }
      }
  }
}

TEST_CASE("the paper's pattern is 127 x 91 with 108 open cells (0.93 %)", "[coded_aperture]") {
  const auto aperture = singer_ura(107, 127, 91);
  CHECK(aperture.width == 127);
  CHECK(aperture.height == 91);
  CHECK(aperture.open_cells() == 108);
  CHECK(double(aperture.open_cells()) / double(aperture.pattern.size()) ==
        Approx(0.00934).epsilon(1e-3));
  CHECK_THROWS_AS(singer_ura(107, 11557 / 7, 6), lwir::InternalError);
}

TEST_CASE("Singer and MURA decoders invert under periodic correlation", "[coded_aperture]") {
  std::vector<CodedAperture> apertures = {
      singer_ura(4, 7, 3), singer_ura(25, 31, 21), mura(5), mura(13), mura(17), mura(29), mura(37)};
  for (const auto& aperture : apertures) {
    INFO(lwir::name_of(aperture.family, lwir::ura::kApertureFamilyNames)
         << " " << aperture.width << "x" << aperture.height);
    const std::vector<double> pattern(aperture.pattern.begin(), aperture.pattern.end());
    const auto correlation =
        periodic_correlation(aperture.decoder, pattern, aperture.width, aperture.height);
    for (std::size_t t = 0; t < correlation.size(); ++t)
      REQUIRE(correlation[t] == Approx(t == 0 ? 1.0 : 0.0).margin(1e-12));
  }
}

TEST_CASE("MURA has (p^2 - 1)/2 open cells and balanced sidelobes", "[coded_aperture]") {
  for (std::uint64_t p : {5, 13, 37}) {
    const auto aperture = mura(p);
    CHECK(aperture.open_cells() == (p * p - 1) / 2);
    CHECK(aperture.pattern[0] == 0);  // A(0, 0)
    CHECK(aperture.pattern[1] == 1);  // A(1, 0): row y = 0, x != 0 is open
    CHECK(aperture.pattern[p] == 0);  // A(0, 1): column x = 0 is closed
  }
  CHECK_THROWS_AS(mura(7), lwir::InternalError);   // 7 = 3 mod 4
  CHECK_THROWS_AS(mura(21), lwir::InternalError);  // not prime
}

TEST_CASE("every direction of the grid sees one full cyclic period of the mosaic",
          "[coded_aperture]") {
  const auto aperture = singer_ura(25, 31, 21);
  const auto cells = mosaic(aperture);
  const int w = aperture.width, h = aperture.height, mw = 2 * w - 1;
  // Centre cell holds pattern (0, 0).
  CHECK(cells[(h - 1) * mw + (w - 1)] == aperture.pattern[0]);
  // Sensor cell p under direction index i sees mosaic cell p - i + (w - 1), whose value must be
  // pattern[(p - i) mod n]: the ideal imaging matrix is a cyclic convolution with the pattern.
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix)
      for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px) {
          const int mx = px - ix + (w - 1), my = py - iy + (h - 1);
          const int cx = ((px - ix) % w + w) % w, cy = ((py - iy) % h + h) % h;
          if (cells[my * mw + mx] != aperture.pattern[cy * w + cx]) FAIL("mismatch");
        }
}
