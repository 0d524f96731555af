#pragma once
// The small camera of the simulator tests (test_kirchhoff_simulator.cpp, test_phase_elements.cpp)
// and paper eq. 5 summed directly over its raster, the independent truth they compare against.
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "common/optics/kirchhoff_simulator.h"

namespace lwir::test {

// A camera of 21 x 21 cells (sensor 1071 um, mask 2091 um; or `cells` x `cells`) whose sensor
// samples include the axis, with a raster over the whole mask or, given raster_side_um, a square
// of that side at its centre; `direction_samples` per axis and direction cell (SimulationConfig).
struct SmallCamera {
  optics::GeometryConfig config;
  std::unique_ptr<optics::CameraGeometry> geometry;
  optics::SimulationPlan plan;
  optics::MaskRaster raster;
  SmallCamera(double mask_distance_um, double wavelength_um, double raster_pitch_um,
              double band_limit_deg = 0, double raster_side_um = 0, int cells = 21,
              int direction_samples = 1) {
    config.mask_distance_um = mask_distance_um;
    config.raster_pitch_um = raster_pitch_um;
    geometry = std::make_unique<optics::CameraGeometry>(config, cells, cells);
    optics::SimulationConfig simulation;
    simulation.band_limit_deg = band_limit_deg;
    simulation.direction_samples = direction_samples;
    simulation.max_sample_pitch_wavelengths = 0.4;  // n = 5 at 10 um: odd, so x = 0 is sampled
    plan = optics::plan_simulation(*geometry, simulation,
                                   optics::SpectralNodes{{wavelength_um}, {1.0}});
    // The tests light the mask from up to 45 degrees, beyond this small camera's own grid.
    plan.max_direction_sin_x =
        std::max(plan.max_direction_sin_x, std::sin(46 * std::numbers::pi / 180));
    raster.pitch_um = raster_pitch_um;
    const double width = raster_side_um > 0 ? raster_side_um : geometry->mask_width_um();
    const double height = raster_side_um > 0 ? raster_side_um : geometry->mask_height_um();
    raster.width_px = static_cast<int>(std::lround(width / raster_pitch_um));
    raster.height_px = static_cast<int>(std::lround(height / raster_pitch_um));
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

// Paper eq. 5 summed directly over the raster pixels (sub x sub points each), each weighted by
// what it transmits (raster.model's levels: 1 and 0 for an amplitude mask), at sensor point
// (px, py), for a unit plane wave along (sin_theta, 0, cos_theta).
inline std::complex<double> direct_kirchhoff(const SmallCamera& camera, double px, double py,
                                             double z, double lambda, double sin_theta, int sub) {
  const auto levels = camera.raster.model.levels(lambda);
  const double k = 2 * std::numbers::pi / lambda, pitch = camera.raster.pitch_um;
  const double cos_theta = std::sqrt(1 - sin_theta * sin_theta);
  std::complex<double> sum = 0;
  for (int iy = 0; iy < camera.raster.height_px; ++iy)
    for (int ix = 0; ix < camera.raster.width_px; ++ix) {
      const auto t = camera.raster.transmission[std::size_t(iy) * camera.raster.width_px + ix]
                         ? levels.open
                         : levels.closed;
      if (t == 0.0) continue;
      std::complex<double> pixel = 0;
      for (int sy = 0; sy < sub; ++sy)
        for (int sx = 0; sx < sub; ++sx) {
          const double qx = camera.x(ix) + ((sx + 0.5) / sub - 0.5) * pitch;
          const double qy = camera.y(iy) + ((sy + 0.5) / sub - 0.5) * pitch;
          const double s = std::sqrt((px - qx) * (px - qx) + (py - qy) * (py - qy) + z * z);
          pixel += std::polar(0.5 * (cos_theta + z / s) / s, k * (sin_theta * qx + s));
        }
      sum += t * pixel;
    }
  return sum * (pitch * pitch / (sub * sub) / lambda);
}

// The fast field against direct_kirchhoff at sensor samples offset (rows, columns) from the
// centre, for a plane wave at theta_deg snapped to the period's frequency grid (as the simulator
// snaps it): the peak intensity on the sensor, the worst |I_fast - I_direct|, and where.
struct DirectComparison {
  double peak = 0, worst = 0;
  std::string worst_point;
};
inline DirectComparison compare_with_direct(const SmallCamera& camera,
                                            const optics::KirchhoffSimulator& simulator, double z,
                                            double lambda, double theta_deg,
                                            const std::vector<std::pair<int, int>>& offsets,
                                            int sub) {
  auto workspace = simulator.make_workspace();
  const double period = camera.plan.period_x_um;
  const double sin_theta =
      std::round(std::sin(theta_deg * std::numbers::pi / 180) * period / lambda) * lambda / period;
  const double cos_theta = std::sqrt(1 - sin_theta * sin_theta);
  const auto field = simulator.sensor_field(sin_theta / cos_theta, 0, 0, *workspace);
  DirectComparison comparison;
  for (const auto& sample : field.samples)
    comparison.peak = std::max(comparison.peak, double(std::norm(sample)));
  for (const auto& [di, dj] : offsets) {
    const int i = field.rows / 2 + di, j = field.columns / 2 + dj;
    const double px = -0.5 * field.columns * field.pitch_um + (j + 0.5) * field.pitch_um;
    const double py = -0.5 * field.rows * field.pitch_um + (i + 0.5) * field.pitch_um;
    const double direct = std::norm(direct_kirchhoff(camera, px, py, z, lambda, sin_theta, sub));
    const double fast = std::norm(field.samples[std::size_t(i) * field.columns + j]);
    if (std::abs(fast - direct) >= comparison.worst) {
      comparison.worst = std::abs(fast - direct);
      comparison.worst_point = "offset (" + std::to_string(di) + ", " + std::to_string(dj) +
                               "): fast " + std::to_string(fast) + ", direct " +
                               std::to_string(direct);
    }
  }
  return comparison;
}

}  // namespace lwir::test
