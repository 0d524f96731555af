#include "common/recon/sensor_noise.h"

#include <cmath>
#include <numbers>

namespace lwir::recon {

namespace {

// An ideal lens of f-number N (transmission 1) puts pi A L / (1 + 4 N^2) on a pixel of area A
// from a uniform scene of band radiance L: the change of that power per kelvin at T, in W / K.
double lens_pixel_watts_per_kelvin(const optics::CameraRadiometry& camera, double f_number,
                                   double temperature_k) {
  const double pixel_area_m2 = std::pow(camera.pixel_pitch_um * 1e-6, 2);
  return std::numbers::pi * pixel_area_m2 *
         optics::band_radiance_derivative(camera.spectrum, temperature_k) /
         (1 + 4 * f_number * f_number);
}

}  // namespace

SensorDatasheet parse_sensor_datasheet(config::ConfigNode& node) {
  SensorDatasheet sensor;
  sensor.netd_mk = node.get_number("netd_mk", 1e-3, 1e5, sensor.netd_mk);
  sensor.f_number = node.get_number("f_number", 0.1, 100, sensor.f_number);
  sensor.scene_temperature_k =
      node.get_number("scene_temperature_k", 10, 2000, sensor.scene_temperature_k);
  sensor.frame_rate_hz = node.get_number("frame_rate_hz", 1e-3, 1e6, sensor.frame_rate_hz);
  sensor.optics_transmission =
      node.get_number("optics_transmission", 1e-3, 1, sensor.optics_transmission);
  sensor.frames_averaged =
      static_cast<int>(node.get_int("frames_averaged", 1, 1000000, sensor.frames_averaged));
  sensor.fill_factor = node.get_number("fill_factor", 1e-3, 1, sensor.fill_factor);
  sensor.source = node.get_string("source", {}, sensor.source);
  node.finish();
  return sensor;
}

SensorNoise sensor_noise(const SensorDatasheet& sensor, const optics::SceneKelvin& scene,
                         const optics::CameraRadiometry& camera) {
  SensorNoise noise;
  const double n = sensor.f_number;
  noise.pixel_sigma_w = sensor.netd_mk * 1e-3 * sensor.optics_transmission *
                        lens_pixel_watts_per_kelvin(camera, n, sensor.scene_temperature_k);
  noise.cell_sigma_w = camera.binning * noise.pixel_sigma_w;
  noise.frame_sigma_w = noise.cell_sigma_w / std::sqrt(double(sensor.frames_averaged));
  noise.radiance_unit = scene.radiance_unit(camera.spectrum);
  noise.watts_per_f_unit = camera.cell_watts_per_f_radiance() * noise.radiance_unit;
  noise.sigma_f = noise.frame_sigma_w / noise.watts_per_f_unit;
  noise.output_frame_rate_hz = sensor.frame_rate_hz / sensor.frames_averaged;
  noise.kelvin_per_unit = scene.kelvin_per_unit(camera.spectrum, 0.0);
  return noise;
}

double raw_netd_k(const SensorNoise& noise, double uniform_response) {
  return noise.sigma_f / uniform_response * noise.kelvin_per_unit;
}

double ideal_lens_netd_k(const SensorNoise& noise, const optics::CameraRadiometry& camera,
                         double f_number, double temperature_k) {
  return noise.frame_sigma_w / (camera.binning * camera.binning *
                                lens_pixel_watts_per_kelvin(camera, f_number, temperature_k));
}

}  // namespace lwir::recon
