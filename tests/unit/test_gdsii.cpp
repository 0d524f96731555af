#include <libGDSII.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/io/gdsii_writer.h"
#include "test_helpers.h"

using namespace lwir::io;

namespace {
// Independent decoder: (-1)^sign * mantissa / 2^56 * 16^(exponent - 64).
double decode_real8(const std::array<unsigned char, 8>& bytes) {
  std::uint64_t mantissa = 0;
  for (int i = 1; i < 8; ++i) mantissa = (mantissa << 8) | bytes[i];
  const double value = std::ldexp(double(mantissa), -56) * std::pow(16.0, (bytes[0] & 0x7F) - 64);
  return bytes[0] & 0x80 ? -value : value;
}
}  // namespace

TEST_CASE("GDSII reals use the excess-64 hexadecimal format", "[gdsii]") {
  // The UNITS record of a 1 nm / 1 um library as GDSII tools write it; many truncate the last
  // mantissa bit of 1e-3 (...A7 EF), we round it (...A7 F0), which is closer.
  const auto milli = gdsii_real8(1e-3);
  CHECK(std::vector<unsigned char>(milli.begin(), milli.end() - 1) ==
        std::vector<unsigned char>{0x3E, 0x41, 0x89, 0x37, 0x4B, 0xC6, 0xA7});
  CHECK((milli[7] == 0xEF || milli[7] == 0xF0));
  CHECK(gdsii_real8(1e-9) ==
        std::array<unsigned char, 8>{0x39, 0x44, 0xB8, 0x2F, 0xA0, 0x9B, 0x5A, 0x54});
  CHECK(gdsii_real8(1.0) == std::array<unsigned char, 8>{0x41, 0x10, 0, 0, 0, 0, 0, 0});
  CHECK(gdsii_real8(-2.0)[0] == 0xC1);
  for (double value : {1e-3, 1e-9, 3.0, -0.15625, 12345.678})
    CHECK(decode_real8(gdsii_real8(value)) == Approx(value).epsilon(1e-15));
}

TEST_CASE("raster rectangles cover exactly the open pixels", "[gdsii]") {
  std::mt19937 random(4);
  const int width = 37, height = 23;
  std::vector<std::uint8_t> raster(width * height);
  for (auto& value : raster) value = random() % 3 == 0;
  // A solid block that should merge into one rectangle.
  for (int y = 5; y < 15; ++y)
    for (int x = 20; x < 30; ++x) raster[y * width + x] = 1;
  const auto rectangles = raster_rectangles(raster, width, height);
  std::vector<std::uint8_t> covered(raster.size(), 0);
  for (const auto& r : rectangles)
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) covered[y * width + x] += 1;
  CHECK(covered == raster);  // every open pixel once, nothing else
}

TEST_CASE("a written GDSII file reads back through libGDSII", "[gdsii]") {
  lwir::test::ScratchDirectory scratch("gdsii");
  GdsLayout layout;
  layout.rectangles = {{0, 0, 1000, 2000}, {-5000, 3000, -4000, 3500}};
  const auto path = (scratch / "mask.gds").string();
  write_gdsii(path, layout);
  libGDSII::GDSIIData data(path);
  REQUIRE(data.ErrMsg == nullptr);
  const PolygonList polygons = data.GetPolygons(1);
  REQUIRE(polygons.size() == 2);
  double area = 0;  // um^2: database unit 1 nm, user unit 1 um
  for (const auto& polygon : polygons) {
    double twice = 0;
    const std::size_t n = polygon.size() / 2;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = (i + 1) % n;
      twice += polygon[2 * i] * polygon[2 * k + 1] - polygon[2 * k] * polygon[2 * i + 1];
    }
    area += std::abs(twice) / 2;
  }
  CHECK(area == Approx(1.0 * 2.0 + 1.0 * 0.5));
}
