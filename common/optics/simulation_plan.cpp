#include "common/optics/simulation_plan.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lwir::optics {
namespace {

constexpr double kPi = std::numbers::pi;

// The smallest integer >= n whose prime factors are 2, 3, 5 or 7 (FFTW's fast sizes).
int next_smooth(int n) {
  for (int candidate = std::max(1, n);; ++candidate) {
    int rest = candidate;
    for (int factor : {2, 3, 5, 7})
      while (rest % factor == 0) rest /= factor;
    if (rest == 1) return candidate;
  }
}

}  // namespace

SimulationPlan plan_simulation(const CameraGeometry& geometry, const SimulationConfig& config,
                               const SpectralNodes& spectral) {
  SimulationPlan plan;
  // The assembled gap (band and period); the direction range below is the nominal camera's.
  const double z = assembled_gap_um(geometry.config(), config.assembly);
  const double cell = geometry.cell_pitch_um();
  const double sensor_w = geometry.width_cells() * cell, sensor_h = geometry.height_cells() * cell;
  const double reach_x = 0.5 * (geometry.mask_width_um() + sensor_w);
  const double reach_y = 0.5 * (geometry.mask_height_um() + sensor_h);
  // Widest axis-aligned angle from a mask edge to the opposite sensor edge (physics notes: 72 deg
  // for the paper).
  const double band_rad = config.band_limit_deg > 0 ? config.band_limit_deg * kPi / 180
                                                    : std::atan(std::max(reach_x, reach_y) / z);
  plan.band_sin = std::sin(band_rad);
  // A hard cut of the angular spectrum leaves an end-point term (a few % for small apertures,
  // tested); a raised-cosine roll-off over the last degrees removes it.
  plan.taper_start_sin = std::sin(std::max(0.0, band_rad - config.band_taper_deg * kPi / 180));
  // Period rule: periodic copies of the mask must stay out of reach of the sensor for every
  // propagated angle: P >= (W_mask + W_sensor) / 2 + z tan(phi_max).
  const double reach = z * std::tan(band_rad);
  plan.period_cells_x = next_smooth(static_cast<int>(std::ceil((reach_x + reach) / cell)));
  plan.period_cells_y = next_smooth(static_cast<int>(std::ceil((reach_y + reach) / cell)));
  plan.period_x_um = plan.period_cells_x * cell;
  plan.period_y_um = plan.period_cells_y * cell;
  plan.wavelengths_um = spectral.wavelengths_um;
  plan.weights = spectral.weights;
  const double pitch = geometry.config().pixel_pitch_um;
  for (double lambda : plan.wavelengths_um)
    plan.samples_per_pixel.push_back(
        static_cast<int>(std::ceil(pitch / (config.max_sample_pitch_wavelengths * lambda) - 1e-9)));
  plan.direction_samples = config.direction_samples;
  plan.direction_step_tan_x = geometry.direction_tangent_x(1) - geometry.direction_tangent_x(0);
  plan.direction_step_tan_y = geometry.direction_tangent_y(1) - geometry.direction_tangent_y(0);
  // The sub-directions of the outermost cells reach (s - 1) / 2s of a step beyond their centres.
  const double spread = config.direction_samples > 1
                            ? 0.5 * (config.direction_samples - 1) / config.direction_samples
                            : 0.0;
  // |u_x| = |t_x| / sqrt(1 + t_x^2 + t_y^2) is largest at the widest t_x and t_y = 0.
  const double tx = std::max(std::abs(geometry.direction_tangent_x(0)),
                             std::abs(geometry.direction_tangent_x(geometry.width_cells() - 1))) +
                    spread * std::abs(plan.direction_step_tan_x);
  const double ty = std::max(std::abs(geometry.direction_tangent_y(0)),
                             std::abs(geometry.direction_tangent_y(geometry.height_cells() - 1))) +
                    spread * std::abs(plan.direction_step_tan_y);
  plan.max_direction_sin_x = tx / std::sqrt(1 + tx * tx);
  plan.max_direction_sin_y = ty / std::sqrt(1 + ty * ty);
  plan.mask_offset_x_um = config.assembly.offset_x_um;
  plan.mask_offset_y_um = config.assembly.offset_y_um;
  return plan;
}

}  // namespace lwir::optics
