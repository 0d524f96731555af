#pragma once
// The `reconstruct` config section, and the checks every input frame passes before it is used.
#include <string>

#include "common/config/config_node.h"
#include "common/recon/decoder_kind.h"

namespace lwir::recon {

// binned: r x s cell images; raw: bolometer frames through the two-point NUC and the binning.
enum class FrameKind { binned, raw };
inline constexpr EnumNames<FrameKind, 2> kFrameKindNames{
    {{FrameKind::binned, "binned"}, {FrameKind::raw, "raw"}}};

struct ReconstructConfig {
  // Frames: an image file, a directory, a glob or `file.h5[:/dataset]`; "" = this run's
  // sensor-sim stack (sensor.h5, /sensor or /raw by input_kind).
  std::string input;
  FrameKind input_kind = FrameKind::binned;
  std::string dataset;                      // dataset of a stack input ("" = /sensor or /raw)
  DecoderKind method = DecoderKind::ustar;  // recon/decoder_kind.h
  // Raw input: the flat-field stacks of the two-point NUC ("" = sensor.h5:/flat_cold, /flat_hot).
  std::string nuc_cold, nuc_hot;
  double nuc_min_response = 0.2;  // pixels responding below this fraction of the median are bad
  double saturation_level = 0;    // raw input values >= this are saturated (0: no check)
  bool skip_bad = false;          // bad frames: warn and count instead of stopping
  int batch = 64;                 // frames per FFT batch
};
ReconstructConfig parse_reconstruct_config(config::ConfigNode& node);

// "" when the frame is usable, else what is wrong with it (NaN / infinite / saturated pixels,
// with the first one's position).
std::string frame_problem(const float* values, int width, int height, double saturation_level);

}  // namespace lwir::recon
