#pragma once
// A run's camera measured for MTF against angle, for each decoder of `mtf.decoders`: from its
// whole F (stage mtf), or, for a camera of one aperture, from the columns of F it needs (stage
// lens-mtf, analysis/psf_mtf.h). mtf-compare measures the runs of a study the same way when the
// study config has `mtf_compare.mtf` (one set of angles and decoders for every camera).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/analysis/mtf_study.h"
#include "common/config/run_config.h"
#include "common/io/artifact.h"
#include "common/recon/measurement.h"

namespace lwir::stages {

struct CameraMtfInputs {
  // Opens the run's artifact of an upstream stage (a stage's own open_input, or a study's
  // open_run_input for another run).
  std::function<io::InputArtifact(const std::string& stage)> open;
  config::RunConfig* run = nullptr;  // the run's config (the column path describes its camera)
  std::filesystem::path run_dir;     // its artifacts: the column cache and the FFT wisdom
};

// A decoder's reconstructed NETD (recon/decoder_noise.h): the spread of a uniform scene's
// reconstruction over noise draws, at the field's centre and at its side borders, in kelvin.
struct DecoderNetd {
  recon::DecoderKind decoder = recon::DecoderKind::ustar;
  double centre_k = 0, edge_k = 0;
  int draws = 0;
};

struct CameraMtf {
  std::string design;  // mask.h5's design label
  int width = 0, height = 0;
  double noise_sigma = 0;
  double kelvin_per_unit = 0;              // one scene unit in kelvin at noise.scene.zero_k
  std::vector<DecoderNetd> netd;           // each decoder's, in the order of config.decoders
  std::vector<analysis::MtfPoint> points;  // each decoder's, in the order of config.decoders
  // A lens camera under noise.model "netd": the ideal lens of its f-number on the same cells
  // (transmission 1; recon::ideal_lens_netd_k), beside its own direct-decoder NETD.
  double lens_f_number = 0, ideal_lens_netd_k = 0;
};

// From F.h5 (and Fstar.h5 for "fstar", ustar.h5 for "ustar"); "direct" needs one aperture.
CameraMtf whole_f_mtf(const CameraMtfInputs& inputs, const analysis::MtfStudyConfig& config,
                      const recon::NoiseConfig& noise);
// From columns of F on demand through the run's column cache: the direct decoder of a camera of
// one aperture (a ConfigError naming the mask otherwise).
CameraMtf columns_mtf(const CameraMtfInputs& inputs, const analysis::MtfStudyConfig& config,
                      const recon::NoiseConfig& noise);

}  // namespace lwir::stages
