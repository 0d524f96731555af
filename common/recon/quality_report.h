#pragma once
// The reconstruction quality report of bfgs-fit (issue 5): a fixed set of scenes imaged through
// the simulated F with the configured noise, reconstructed with (a) the plain URA decoder U^-1
// (flat-field calibrated: one gain so that U^-1 F 1 averages 1), (b) U* and (c) F*, scored by PSNR
// and SSIM (against each scene's own range, and with peak 1), with the time per frame of each
// method and a contact sheet.
#include <string>
#include <vector>

#include "common/config/config_node.h"
#include "common/recon/image_quality.h"
#include "common/recon/ustar.h"
#include "common/ura/coded_aperture.h"

namespace lwir::recon {

// The `quality` section: where KAIST frames for the report are looked for.
struct QualityConfig {
  std::string kaist_root = "../shared/kaist-sample";  // skipped when absent or empty
};
QualityConfig parse_quality_config(config::ConfigNode& node);

struct QualityScene {
  std::string name;
  std::vector<double> truth;  // [s][r] in [0, 1]
};

// The project's test scenes plus, when `kaist_root` holds the KAIST layout, the LWIR frames found
// there (lower band of the frame with the r:s aspect, area-averaged to r x s).
std::vector<QualityScene> quality_scenes(int width, int height, const std::string& kaist_root,
                                         std::uint64_t seed, int test_scene_count = 4);

// PSNR and SSIM per scene against the scene's own range, with the peak-1 figures beside them
// (common/recon/image_quality.h).
struct MethodScore {
  std::vector<ImageScores> scores;  // per scene
  ImageScores mean;
  double seconds_per_frame = 0;
  std::vector<std::vector<double>> reconstructions;
};

struct QualityReport {
  std::vector<QualityScene> scenes;
  MethodScore decoder, ustar, fstar;
  double decoder_gain = 1;  // the flat-field gain of the plain decoder: mean(U^-1 F 1) = 1
};

QualityReport quality_report(const std::vector<float>& f, const std::vector<float>& fstar,
                             const UstarModel& model, const ura::CodedAperture& aperture,
                             double noise_sigma, std::uint64_t seed, const std::string& kaist_root);

void write_contact_sheet(const std::string& path, const QualityReport& report, int width,
                         int height);

}  // namespace lwir::recon
