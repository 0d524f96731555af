#include "common/optics/zone_plate.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/core/errors.h"

namespace lwir::optics {

double Ellipse::area() const {
  return std::numbers::pi * a * b;
}

ZonePlate::ZonePlate(std::array<double, 3> direction, double focal_distance_um,
                     double wavelength_um, int zones)
    : f_(focal_distance_um), lambda_(wavelength_um), zones_(zones) {
  const double norm = std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] +
                                direction[2] * direction[2]);
  if (!(norm > 0) || direction[2] <= 0)
    throw InternalError("zone plate direction must point towards the sensor (+z)");
  if (zones < 1 || f_ <= 0 || lambda_ <= 0) throw InternalError("bad zone plate");
  u_ = {direction[0] / norm, direction[1] / norm, direction[2] / norm};
  phi_ = std::atan2(u_[1], u_[0]);
  focus_ = {f_ * u_[0] / u_[2], f_ * u_[1] / u_[2]};
  chief_path_ = f_ / u_[2];  // |F - C|
}

std::array<double, 2> ZonePlate::focus_offset_um() const {
  return focus_;
}

double ZonePlate::path_difference_um(double x, double y) const {
  const double dx = focus_[0] - x, dy = focus_[1] - y;
  return u_[0] * x + u_[1] * y + std::sqrt(dx * dx + dy * dy + f_ * f_) - chief_path_;
}

int ZonePlate::zone_of(double path_difference_um) const {
  return static_cast<int>(std::floor(path_difference_um / (lambda_ / 2)));
}

bool ZonePlate::is_open(double path_difference_um, double limit_um) const {
  return path_difference_um < limit_um && zone_of(path_difference_um) % 2 == 0;
}

Ellipse ZonePlate::level_ellipse(double d) const {
  const double c = u_[2];
  const double s = std::sqrt(std::max(0.0, 1 - c * c));
  Ellipse ellipse;
  ellipse.b = std::sqrt(2 * f_ * d / c + d * d / (c * c));
  ellipse.a = ellipse.b / c;
  ellipse.phi = phi_;
  const double offset = -d * s / (c * c);
  ellipse.centre_x = offset * std::cos(phi_);
  ellipse.centre_y = offset * std::sin(phi_);
  return ellipse;
}

double ZonePlate::path_difference_for_semi_minor(double b_um) const {
  const double c = u_[2];
  return c * (std::sqrt(f_ * f_ + b_um * b_um) - f_);
}

double ZonePlate::limit_after_reductions(int steps) const {
  if (steps > max_reductions()) throw InternalError("zone plate reduced past its central zone");
  // Start at the outer boundary of the outermost open zone (zones_-1 if even, else zones_-2).
  int zone = (zones_ - 1) % 2 == 0 ? zones_ - 1 : zones_ - 2;
  double b = zone_boundary(zone + 1).b;
  for (int step = 0; step < steps; ++step) {
    const double inner = zone == 0 ? 0.0 : zone_boundary(zone).b;
    const double zone_width = zone_boundary(zone + 1).b - inner;
    b -= 0.1 * zone_width;
    if (b <= inner + 1e-9 * zone_width) {  // this open zone is gone: skip the closed one below
      zone -= 2;
      b = zone_boundary(zone + 1).b;
    }
  }
  return path_difference_for_semi_minor(b);
}

int ZonePlate::max_reductions() const {
  const int outer_open = (zones_ - 1) % 2 == 0 ? zones_ - 1 : zones_ - 2;
  // Ten steps remove each open zone; the central zone keeps its last tenth.
  return 10 * (outer_open / 2) + 9;
}

std::complex<double> ZonePlate::focal_contribution(double x, double y, double area_um2) const {
  const double dx = focus_[0] - x, dy = focus_[1] - y;
  const double s = std::sqrt(dx * dx + dy * dy + f_ * f_);
  const double delta = u_[0] * x + u_[1] * y + s - chief_path_;
  const double obliquity = 0.5 * (u_[2] + f_ / s);
  return std::polar(obliquity * area_um2 / (lambda_ * s), 2 * std::numbers::pi * delta / lambda_);
}

}  // namespace lwir::optics
