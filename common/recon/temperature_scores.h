#pragma once
// Reconstructions scored as temperature maps (issue 36; docs/reconstruction.md, "Temperature
// maps"): scene values turned into kelvin by the scene's mapping (optics::SceneKelvin: linear in
// band radiance, the exact response x Planck integral), then the RMS error in kelvin and the PSNR
// against the true map's range in kelvin. The mapping is tabulated on [min_value, max_value]
// scene units (4097 nodes, linear between: microkelvin here); values outside are clamped to it.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/optics/radiometry.h"

namespace lwir::recon {

class TemperatureMap {
 public:
  // [-2, 3] scene units: about 240 to 345 K for the default 293 / 313 K on 8-14 um.
  TemperatureMap(const optics::SceneKelvin& scene, const optics::SpectrumConfig& spectrum,
                 double min_value = -2, double max_value = 3, int nodes = 4097);
  double kelvin(double value) const;

 private:
  double min_value_, step_;
  std::vector<double> kelvin_;
};

struct TemperatureScore {
  double rmse_k = 0;         // RMS of the reconstructed minus the true temperature
  double range_k = 0;        // the true map's max - min
  double psnr_range_db = 0;  // 20 log10(range_k / rmse_k)
};
TemperatureScore score_temperature(const std::vector<double>& truth,
                                   const std::vector<double>& estimate, const TemperatureMap& map);
// The mean of each figure over scenes.
TemperatureScore mean_temperature_score(const std::vector<TemperatureScore>& scores);

// The temperature scale of a stack's scene values, stored beside its truth (sensor.h5's
// `scene_kelvin` attribute, docs/artifacts.md): the scene's mapping and the spectrum section of
// the config slice of the F that imaged it, so that a stage reading neither section
// (reconstruct) scores its reconstructions in kelvin by the same mapping.
struct TemperatureScale {
  optics::SceneKelvin scene;
  nlohmann::json spectrum = nlohmann::json::object();
  std::string to_json() const;
  // A RuntimeError naming `file` when the text is not such a record.
  static TemperatureScale from_json(const std::string& text, const std::string& file);
  TemperatureMap map() const;
};

}  // namespace lwir::recon
