#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "common/optics/zone_plate.h"

using namespace lwir::optics;

namespace {
constexpr double kLambda = 10.0, kFocal = 3200.0;

// Rasterises the open zones of a plate at `pitch` and returns the open area (um^2) and the focal
// field sum (Kirchhoff, unit incident amplitude).
std::pair<double, std::complex<double>> rasterise(const ZonePlate& plate, double pitch,
                                                  double half_extent) {
  double area = 0;
  std::complex<double> field = 0;
  const int n = static_cast<int>(std::ceil(half_extent / pitch));
  for (int iy = -n; iy < n; ++iy)
    for (int ix = -n; ix < n; ++ix) {
      const double x = (ix + 0.5) * pitch, y = (iy + 0.5) * pitch;
      if (!plate.is_open(plate.path_difference_um(x, y), plate.full_limit_um())) continue;
      area += pitch * pitch;
      field += plate.focal_contribution(x, y, pitch * pitch);
    }
  return {area, field};
}
}  // namespace

TEST_CASE("on-axis zone radii are r_n = sqrt(n lambda f + n^2 lambda^2 / 4)", "[zone_plate]") {
  const ZonePlate plate({0, 0, 1}, kFocal, kLambda, 3);
  for (int n = 1; n <= 6; ++n) {
    const double expected = std::sqrt(n * kLambda * kFocal + n * n * kLambda * kLambda / 4);
    const Ellipse boundary = plate.zone_boundary(n);
    CHECK(boundary.a == Approx(expected).epsilon(1e-12));
    CHECK(boundary.b == Approx(expected).epsilon(1e-12));
    CHECK(plate.path_difference_um(expected, 0) == Approx(n * kLambda / 2).epsilon(1e-10));
    CHECK(plate.path_difference_um(0, -expected) == Approx(n * kLambda / 2).epsilon(1e-10));
  }
  // Physics notes section 4: r1 = 179, r2 = 253, r3 = 310 um.
  CHECK(plate.zone_boundary(1).b == Approx(179).margin(0.5));
  CHECK(plate.zone_boundary(2).b == Approx(253).margin(0.5));
  CHECK(plate.zone_boundary(3).b == Approx(310).margin(0.5));
}

TEST_CASE("off-axis zone boundaries are the ellipses of the physics notes", "[zone_plate]") {
  for (double theta_deg : {10.0, 30.0, 45.0, 54.7}) {
    const double theta = theta_deg * std::numbers::pi / 180, phi = 0.6;
    const std::array<double, 3> u = {std::sin(theta) * std::cos(phi),
                                     std::sin(theta) * std::sin(phi), std::cos(theta)};
    const ZonePlate plate(u, kFocal, kLambda, 3);
    const double c = std::cos(theta), s = std::sin(theta);
    for (int n = 1; n <= 3; ++n) {
      INFO("theta " << theta_deg << " zone " << n);
      // Notes: b_n = sqrt(n lambda f / cos + (n lambda / (2 cos))^2), a_n = b_n / cos, centre at
      // xi_n = -f tan - n lambda sin / (2 cos^2) from the foot of the focus, along phi.
      const double b = std::sqrt(n * kLambda * kFocal / c + std::pow(n * kLambda / (2 * c), 2));
      const double a = b / c;
      const double xi = -kFocal * s / c - n * kLambda * s / (2 * c * c);
      const double foot = kFocal * s / c;  // the focus foot lies f tan(theta) from the chief point
      for (int k = 0; k < 16; ++k) {
        const double t = 2 * std::numbers::pi * k / 16;
        const double along = foot + xi + a * std::cos(t), across = b * std::sin(t);
        const double x = along * std::cos(phi) - across * std::sin(phi);
        const double y = along * std::sin(phi) + across * std::cos(phi);
        REQUIRE(plate.path_difference_um(x, y) == Approx(n * kLambda / 2).epsilon(1e-9));
      }
      const Ellipse boundary = plate.zone_boundary(n);
      CHECK(boundary.a == Approx(a).epsilon(1e-12));
      CHECK(boundary.b == Approx(b).epsilon(1e-12));
      CHECK(boundary.centre_x == Approx((foot + xi) * std::cos(phi)).margin(1e-9));
      CHECK(boundary.centre_y == Approx((foot + xi) * std::sin(phi)).margin(1e-9));
    }
  }
}

TEST_CASE("rasterised open area matches the analytic zone areas, on and off axis", "[zone_plate]") {
  for (double theta_deg : {0.0, 40.0}) {
    const double theta = theta_deg * std::numbers::pi / 180;
    const ZonePlate plate({std::sin(theta), 0, std::cos(theta)}, kFocal, kLambda, 3);
    // Zones 1 and 3 open: pi (a1 b1 + a3 b3 - a2 b2).
    const double analytic = plate.zone_boundary(1).area() + plate.zone_boundary(3).area() -
                            plate.zone_boundary(2).area();
    const auto [area, field] = rasterise(plate, 0.5, 600);
    INFO("theta " << theta_deg);
    CHECK(area == Approx(analytic).epsilon(2e-3));
  }
}

TEST_CASE("zone-plate focal gain: open zones add in phase, I ~ (2 N_open)^2", "[zone_plate]") {
  // One open zone: I ~ 4; zones 1 and 3 open: I ~ 16 (physics notes section 3). The Kirchhoff
  // obliquity and 1/s fall-off make the exact values slightly lower.
  const auto [area1, field1] = rasterise(ZonePlate({0, 0, 1}, kFocal, kLambda, 1), 0.5, 200);
  CHECK(std::norm(field1) == Approx(4).epsilon(0.01));
  const auto [area3, field3] = rasterise(ZonePlate({0, 0, 1}, kFocal, kLambda, 3), 0.5, 330);
  CHECK(std::norm(field3) == Approx(16).epsilon(0.02));
  // Off axis the plate focuses its design direction just as well.
  const double theta = 45 * std::numbers::pi / 180;
  const auto [area45, field45] =
      rasterise(ZonePlate({std::sin(theta), 0, std::cos(theta)}, kFocal, kLambda, 3), 0.5, 600);
  CHECK(std::norm(field45) == Approx(16).epsilon(0.05));
}

TEST_CASE("diameter reduction steps 0.1 zone width and skips closed zones", "[zone_plate]") {
  const ZonePlate plate({0, 0, 1}, kFocal, kLambda, 3);
  const double b1 = plate.zone_boundary(1).b, b2 = plate.zone_boundary(2).b,
               b3 = plate.zone_boundary(3).b;
  CHECK(plate.limit_after_reductions(0) == Approx(plate.full_limit_um()));
  CHECK(plate.level_ellipse(plate.limit_after_reductions(1)).b == Approx(b3 - 0.1 * (b3 - b2)));
  CHECK(plate.level_ellipse(plate.limit_after_reductions(5)).b == Approx(b3 - 0.5 * (b3 - b2)));
  // Ten steps remove zone 3; the closed zone 2 is skipped, so the limit is the outer edge of
  // zone 1.
  CHECK(plate.level_ellipse(plate.limit_after_reductions(10)).b == Approx(b1));
  CHECK(plate.level_ellipse(plate.limit_after_reductions(11)).b == Approx(0.9 * b1));
  CHECK(plate.max_reductions() == 19);
  CHECK_THROWS(plate.limit_after_reductions(20));
}
