// The fast angular-spectrum simulator against closed forms and a direct quadrature of paper eq. 5.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>

#include "common/optics/sensor_simulation.h"

using namespace lwir::optics;
constexpr double kPi = std::numbers::pi;

namespace {

// A camera of 21 x 21 cells (sensor 1071 um, mask 2091 um) whose sensor samples include the axis.
struct SmallCamera {
  GeometryConfig config;
  std::unique_ptr<CameraGeometry> geometry;
  SimulationPlan plan;
  MaskRaster raster;
  SmallCamera(double mask_distance_um, double wavelength_um, double raster_pitch_um) {
    config.mask_distance_um = mask_distance_um;
    config.raster_pitch_um = raster_pitch_um;
    geometry = std::make_unique<CameraGeometry>(config, 21, 21);
    SimulationConfig simulation;
    simulation.max_sample_pitch_wavelengths = 0.4;  // n = 5 at 10 um: odd, so x = 0 is sampled
    plan = plan_simulation(*geometry, simulation, SpectralNodes{{wavelength_um}, {1.0}});
    raster.pitch_um = raster_pitch_um;
    raster.width_px = static_cast<int>(std::lround(geometry->mask_width_um() / raster_pitch_um));
    raster.height_px = static_cast<int>(std::lround(geometry->mask_height_um() / raster_pitch_um));
    raster.transmission.assign(std::size_t(raster.width_px) * raster.height_px, 0);
  }
  // Mask coordinates of raster pixel centres.
  double x(int ix) const { return (ix + 0.5 - 0.5 * raster.width_px) * raster.pitch_um; }
  double y(int iy) const { return (iy + 0.5 - 0.5 * raster.height_px) * raster.pitch_um; }
  template <class Inside>
  void open_where(Inside inside) {
    for (int iy = 0; iy < raster.height_px; ++iy)
      for (int ix = 0; ix < raster.width_px; ++ix)
        raster.transmission[std::size_t(iy) * raster.width_px + ix] = inside(x(ix), y(iy));
  }
};

}  // namespace

TEST_CASE("on-axis field behind a circular aperture matches the Kirchhoff closed form",
          "[simulation]") {
  const double lambda = 10, z = 3200, a = 500;
  SmallCamera camera(z, lambda, 0.5);
  camera.open_where([&](double x, double y) { return x * x + y * y <= a * a; });
  const SensorSimulator simulator(*camera.geometry, camera.raster, camera.plan, FieldWeighting::field);
  auto workspace = simulator.make_workspace();
  const auto field = simulator.sensor_field(0, 0, 0, *workspace);
  REQUIRE(field.columns % 2 == 1);
  const auto centre = field.samples[std::size_t(field.rows / 2) * field.columns + field.columns / 2];
  // Physics notes section 3: U = e^{ikz} - 1/2 (1 + z/R) e^{ikR}, R = sqrt(z^2 + a^2).
  const double k = 2 * kPi / lambda, r = std::hypot(z, a);
  const std::complex<double> expected = std::polar(1.0, k * z) - 0.5 * (1 + z / r) * std::polar(1.0, k * r);
  INFO("fast " << std::norm(centre) << ", closed form " << std::norm(expected));
  CHECK(std::norm(std::complex<double>(centre)) == Approx(std::norm(expected)).epsilon(0.005));
}
