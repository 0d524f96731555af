#include "common/recon/measurement.h"

#include <fmt/format.h>

#include <cmath>

#include "common/config/config_enum.h"
#include "common/core/errors.h"
#include "common/optics/imaging_matrix.h"

namespace lwir::recon {

NoiseConfig parse_noise_config(config::ConfigNode& node) {
  NoiseConfig config;
  // Read only when given, so that the slice of a relative-noise run stays what it was.
  if (node.has("model")) config.model = config::get_enum(node, "model", kNoiseModelNames);
  if (config.model != NoiseModel::netd)
    node.reject_if_present("sensor", "only used when noise.model is \"netd\"");
  // The scene's kelvin mapping holds under every rule (edges in kelvin, NETD in mK); read under
  // the others only when given, as above.
  if (config.model == NoiseModel::netd || node.has("scene")) {
    auto scene = node.optional_child("scene");
    config.scene.zero_k = scene.get_number("zero_k", 1, 5000, config.scene.zero_k);
    config.scene.one_k = scene.get_number("one_k", 1, 5000, config.scene.one_k);
    if (!(config.scene.one_k > config.scene.zero_k))
      scene.fail("one_k", fmt::format("{} K must exceed zero_k ({} K)", config.scene.one_k,
                                      config.scene.zero_k));
    scene.finish();
  }
  if (config.model == NoiseModel::absolute) {
    node.reject_if_present("relative_sigma", "only used when noise.model is \"relative\"");
    config.absolute_sigma = node.get_number("absolute_sigma", 0.0, 1e12);
  } else if (config.model == NoiseModel::netd) {
    node.reject_if_present("relative_sigma", "only used when noise.model is \"relative\"");
    node.reject_if_present("absolute_sigma", "only used when noise.model is \"absolute\"");
    auto sensor = node.optional_child("sensor");
    config.sensor = parse_sensor_datasheet(sensor);
  } else {
    node.reject_if_present("absolute_sigma", "only used when noise.model is \"absolute\"");
    config.relative_sigma = node.get_number("relative_sigma", 0.0, 1.0, 0.0014);
  }
  config.seed = static_cast<std::uint64_t>(node.get_int("seed", 0, std::int64_t(1) << 62, 1));
  node.finish();
  return config;
}

double full_scale_signal(const std::vector<float>& f, std::size_t n) {
  return largest_row_sum(f, n, n);
}

std::vector<float> flat_response(const std::vector<float>& f, std::size_t n) {
  std::vector<float> flat(n);
  for (std::size_t p = 0; p < n; ++p) {
    double sum = 0;
    for (std::size_t j = 0; j < n; ++j) sum += f[p * n + j];
    flat[p] = float(sum);
  }
  return flat;
}

double noise_sigma(const NoiseConfig& noise, const std::vector<float>& f, std::size_t n) {
  return noise.sigma_for(full_scale_signal(f, n));
}

NoiseConfig NoiseConfig::resolved_for(const optics::CameraRadiometry& camera) const {
  NoiseConfig noise = *this;
  if (model == NoiseModel::netd) {
    noise.sensor_noise = recon::sensor_noise(sensor, scene, camera);
    noise.resolved = true;
  }
  return noise;
}

double NoiseConfig::sigma_for(double full_scale) const {
  if (model == NoiseModel::absolute) return absolute_sigma;
  if (model == NoiseModel::relative) return relative_sigma * full_scale;
  if (!resolved)
    throw RuntimeError(
        "noise.model \"netd\": sigma asked before the camera's radiometry was "
        "given (an internal error)");
  return sensor_noise.sigma_f;
}

std::string NoiseConfig::describe() const {
  if (model == NoiseModel::absolute) return "absolute, the same for every camera";
  if (model == NoiseModel::relative)
    return fmt::format("{:g} % of full scale", 100 * relative_sigma);
  std::string text = fmt::format(
      "the sensor's NETD {:g} mK at f/{:g}, {:g} K, {:g} Hz, {} frame(s) averaged; scene {:g} .. "
      "{:g} K",
      sensor.netd_mk, sensor.f_number, sensor.scene_temperature_k, sensor.frame_rate_hz,
      sensor.frames_averaged, scene.zero_k, scene.one_k);
  if (resolved)
    text += fmt::format(" (sigma {:.4g} W per cell = {:.4g} in F's units)",
                        sensor_noise.frame_sigma_w, sensor_noise.sigma_f);
  return text;
}

nlohmann::json NoiseConfig::to_json() const {
  if (model == NoiseModel::absolute)
    return {{"model", name_of(model, kNoiseModelNames)}, {"sigma", absolute_sigma}};
  if (model == NoiseModel::relative)
    return {{"model", name_of(model, kNoiseModelNames)}, {"relative_sigma", relative_sigma}};
  nlohmann::json record = {{"model", name_of(model, kNoiseModelNames)},
                           {"sensor",
                            {{"netd_mk", sensor.netd_mk},
                             {"f_number", sensor.f_number},
                             {"scene_temperature_k", sensor.scene_temperature_k},
                             {"frame_rate_hz", sensor.frame_rate_hz},
                             {"optics_transmission", sensor.optics_transmission},
                             {"frames_averaged", sensor.frames_averaged},
                             {"fill_factor", sensor.fill_factor},
                             {"source", sensor.source}}},
                           {"scene", {{"zero_k", scene.zero_k}, {"one_k", scene.one_k}}}};
  if (resolved)
    record["camera"] = {{"pixel_sigma_w", sensor_noise.pixel_sigma_w},
                        {"cell_sigma_w", sensor_noise.cell_sigma_w},
                        {"frame_sigma_w", sensor_noise.frame_sigma_w},
                        {"scene_unit_radiance_w_per_m2_sr", sensor_noise.radiance_unit},
                        {"cell_watts_per_f_unit", sensor_noise.watts_per_f_unit},
                        {"sigma", sensor_noise.sigma_f},
                        {"output_frame_rate_hz", sensor_noise.output_frame_rate_hz}};
  return record;
}

NoiseConfig noise_for_imaging_matrix(const NoiseConfig& noise, const io::InputArtifact& f_input) {
  if (noise.model != NoiseModel::netd) return noise;
  return noise.resolved_for(
      optics::read_imaging_matrix_radiometry(f_input, "for noise.model \"netd\""));
}

double linear_decoder_noise(const std::vector<float>& decoder, std::size_t columns, std::size_t i,
                            double sigma) {
  double sum = 0;
  for (std::size_t k = 0; k < columns; ++k)
    sum += double(decoder[i * columns + k]) * decoder[i * columns + k];
  return sigma * std::sqrt(sum);
}

std::vector<double> dense_product(const std::vector<float>& matrix, std::size_t n,
                                  const std::vector<double>& x) {
  std::vector<double> y(n, 0.0);
  for (std::size_t p = 0; p < n; ++p) {
    double sum = 0;
    const float* row = matrix.data() + p * n;
    for (std::size_t j = 0; j < n; ++j) sum += double(row[j]) * x[j];
    y[p] = sum;
  }
  return y;
}

}  // namespace lwir::recon
