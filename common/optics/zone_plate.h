#pragma once
// Off-axis binary Fresnel zone plate from the interference model (physics notes section 4): a
// plane wave travelling along unit vector u is focused at F, a distance f below the plate's chief
// point C along z. For a mask point Q the path difference is
//   delta(Q) = u.(Q - C) + |F - Q| - |F - C|   (>= 0, zero at C),
// zone n (0-based) holds delta in [n lambda/2, (n+1) lambda/2), and even zones are open (the
// central zone is open). The level sets delta = const are exact ellipses, so the zone boundaries
// are computed without any paraxial approximation. All lengths in micrometres, relative to C.
#include <array>
#include <complex>

namespace lwir::optics {

// An ellipse with semi-axis `a` along the unit vector (cos phi, sin phi) and `b` across it.
struct Ellipse {
  double centre_x = 0, centre_y = 0;
  double a = 0, b = 0;
  double phi = 0;
  double area() const;
};

class ZonePlate {
 public:
  // `direction` need not be normalised but must have a positive z component.
  ZonePlate(std::array<double, 3> direction, double focal_distance_um, double wavelength_um,
            int zones);

  const std::array<double, 3>& direction() const { return u_; }
  double focal_distance_um() const { return f_; }
  double wavelength_um() const { return lambda_; }
  int zones() const { return zones_; }
  double cos_theta() const { return u_[2]; }
  double tilt_azimuth() const { return phi_; }
  // Focus relative to C: (f ux/uz, f uy/uz), at depth f.
  std::array<double, 2> focus_offset_um() const;

  double path_difference_um(double x, double y) const;
  // 0-based zone of a path difference.
  int zone_of(double path_difference_um) const;
  // Transmission under an outer limit on delta (the full plate: zones * lambda / 2).
  bool is_open(double path_difference_um, double limit_um) const;
  double full_limit_um() const { return zones_ * lambda_ / 2; }

  // The level set delta = value: semi-axes b = sqrt(2 f d / c + d^2 / c^2), a = b / c, centre
  // offset -d sin(theta) / c^2 along the tilt (d = value, c = cos theta).
  Ellipse level_ellipse(double path_difference_um) const;
  Ellipse zone_boundary(int n) const { return level_ellipse(n * lambda_ / 2); }
  // Inverse of the semi-minor axis: the delta whose level ellipse has semi-axis b.
  double path_difference_for_semi_minor(double b_um) const;

  // Outer limit after `steps` diameter reductions of 0.1 of the width (in b) of the zone the
  // limit lies in; a closed zone reached this way is skipped. Never removes the central zone.
  double limit_after_reductions(int steps) const;
  // Number of reductions that still leave part of the central zone.
  int max_reductions() const;

  // Kirchhoff contribution of a mask element of area dA at Q to the field at F, for unit incident
  // amplitude and without the constant -i (paper eq. 5 with the scene at infinity):
  //   exp(i k delta) (cos theta + f/s) / 2 * dA / (lambda s),  s = |F - Q|.
  std::complex<double> focal_contribution(double x, double y, double area_um2) const;

 private:
  std::array<double, 3> u_;
  double f_, lambda_;
  int zones_;
  double phi_;
  std::array<double, 2> focus_;
  double chief_path_;
};

}  // namespace lwir::optics
