#pragma once
// The reconstructed noise of a decoder (docs/reconstruction.md, "Reconstructed NETD"): the
// standard deviation of its reconstruction of a uniform scene over noise draws. For a linear
// decoder D that is the deviation of D n alone, sigma sqrt(sum_k D_ik^2) per output pixel, so the
// draws reconstruct noise frames only. Reported at the field's centre and at its edge.
#include <cstdint>
#include <nlohmann/json.hpp>

#include "common/recon/measurement.h"
#include "common/recon/reconstructor.h"

namespace lwir::recon {

struct DecoderNoise {
  double centre = 0;  // scene units: the 3 x 3 cells at the field's centre
  double edge = 0;    // the 3 x 3 cells at the middle of the left and of the right border
  int draws = 0;
};
// `draws` frames of N(0, sigma^2) per cell (streams stream, stream + 1, ...) through `decoder`.
DecoderNoise decoder_noise(const Reconstructor& decoder, int width, int height, double sigma,
                           int draws, std::uint64_t stream);

// The noise figures of one camera and its decoders for logs and artifacts: the raw frame's NETD
// (a uniform-scene step that moves the centre / edge cell by one sigma) and each decoder's
// reconstructed noise, in scene units and in mK at the scene's zero_k (the scene's kelvin mapping,
// noise.scene, holds under every noise rule; only netd sets sigma from the sensor).
struct CameraNoiseReport {
  double sigma = 0;                     // F's units
  double raw_centre = 0, raw_edge = 0;  // scene units: sigma / (F 1) at the cells
  std::vector<std::pair<std::string, DecoderNoise>> decoders;
  optics::SceneKelvin scene;   // what scene values 0 and 1 are
  double kelvin_per_unit = 0;  // one scene unit in kelvin at zero_k (0: no kelvin scale known)
  // netd only: the NETD of an ideal lens camera of the datasheet's f-number and transmission on
  // the same cells and averaging (NETD / binning / sqrt(frames)), kelvin; and the sensor record.
  double lens_netd_k = 0;
  std::string lens_label;
  nlohmann::json noise;
  // The quality scenes as temperature maps per decoder: {rmse_k, psnr_range_db, range_k, scenes}
  // (recon/temperature_scores.h; set by bfgs-fit).
  nlohmann::json temperature_maps = nlohmann::json::object();
  nlohmann::json to_json() const;
  // One line per figure, "raw frame: ..." then "<decoder>: ...".
  std::vector<std::string> lines() const;
};
// `spectrum`: the camera's (F.h5's recorded slice), for the kelvin scale.
CameraNoiseReport camera_noise_report(const NoiseConfig& resolved_noise, double sigma,
                                      const std::vector<float>& flat_response, int width,
                                      int height, const optics::SpectrumConfig& spectrum);

}  // namespace lwir::recon
