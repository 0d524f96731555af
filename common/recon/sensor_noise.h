#pragma once
// The microbolometer's own noise from its datasheet (docs/reconstruction.md, "Noise model",
// netd): the NETD at reference optics turned into a noise power per pixel, per cell of binned
// pixels and per output frame, and into F's units for a camera and its scene units.
//
// A datasheet NETD is measured behind an ideal lens of f-number N_ref and transmission tau_ref
// looking at a blackbody near T_ref. Such a lens puts E = tau pi L / (1 + 4 N^2) on the focal
// plane, so a pixel of area A (pitch^2) sees dP/dT = tau pi A (dL/dT) / (1 + 4 N^2), and its
// noise, the power of one NETD, is
//     sigma_pixel = NETD tau_ref pi A (dL/dT)(T_ref) / (1 + 4 N_ref^2)        [W]
// in the same response-weighted watts as F's radiometric scale (optics/radiometry.h). A cell of
// b x b pixels adds their signals (b^2) and their independent noise (b): sigma_cell = b
// sigma_pixel; averaging n frames: sigma_frame = sigma_cell / sqrt(n). The noise does not depend
// on the optics in front (Johnson, 1/f and thermal-fluctuation noise of the detector and its
// read-out), so every camera on the sensor has the same sigma_frame in watts.
#include <string>

#include "common/config/config_node.h"
#include "common/optics/radiometry.h"

namespace lwir::recon {

// `noise.sensor`: the datasheet and how the camera uses the sensor.
struct SensorDatasheet {
  double netd_mk = 50;
  double f_number = 1;               // N_ref of the datasheet's NETD
  double scene_temperature_k = 300;  // T_ref
  double frame_rate_hz = 30;         // the rate the NETD is given at (the camera's own rate)
  double optics_transmission = 1;    // tau_ref of the reference lens
  int frames_averaged = 1;           // raw frames per output frame
  double fill_factor = 0.8;          // absorbing area / pitch^2 (absorbed power = this x incident)
  std::string source =
      "class value of 17 um 384 x 288 uncooled microbolometers (PICO384 Gen2 class); the "
      "PICO384 Gen2 datasheet could not be consulted here";
};
SensorDatasheet parse_sensor_datasheet(config::ConfigNode& node);

// The noise chain of one camera on the sensor.
struct SensorNoise {
  double pixel_sigma_w = 0;     // one raw frame, one bolometer pixel
  double cell_sigma_w = 0;      // one raw frame, one cell of binning^2 pixels
  double frame_sigma_w = 0;     // one output frame (frames_averaged raw frames), one cell
  double radiance_unit = 0;     // W / (m^2 sr) of one scene unit (optics::SceneKelvin)
  double watts_per_f_unit = 0;  // cell watts per unit of F x one scene unit
  double sigma_f = 0;           // frame_sigma_w in F's units: the sigma of y = F x + n
  double output_frame_rate_hz = 0;
  double kelvin_per_unit = 0;  // one scene unit in kelvin at the scene's zero_k (local slope)
};
SensorNoise sensor_noise(const SensorDatasheet& sensor, const optics::SceneKelvin& scene,
                         const optics::CameraRadiometry& camera);

// The raw frame's NETD of a cell whose response to a uniform scene (F 1, F's units) is
// `uniform_response`: the scene step in kelvin, at the scene's zero_k, that moves it by one
// sigma_f. In kelvin.
double raw_netd_k(const SensorNoise& noise, double uniform_response);

// The NETD of an ideal lens camera of `f_number` (transmission 1) on the same cells and output
// frames, at a scene of `temperature_k`: one frame's cell sigma over the change per kelvin of
// its cell power b^2 pi A_pixel L'(T) / (1 + 4 N^2). A simulated lens camera's NETD over this is
// one over its transmission. In kelvin.
double ideal_lens_netd_k(const SensorNoise& noise, const optics::CameraRadiometry& camera,
                         double f_number, double temperature_k);

}  // namespace lwir::recon
