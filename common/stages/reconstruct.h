#pragma once
// Stage `reconstruct` (paper section 4.3): sensor images to scene images. Binned r x s sensor
// images, or raw bolometer frames through a two-point NUC, 3x3 binning and the crop to the active
// area; reconstructed with U* (default), the plain URA decoder or the dense F*. Writes a float EXR
// and an 8-bit PNG preview per input image (an HDF5 stack for a stack input) under
// artifacts/<run>/reconstruct/, and a manifest reconstruct.h5 (docs/reconstruction.md).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"
#include "common/recon/image_quality.h"
#include "common/recon/temperature_scores.h"

namespace lwir::stages {

void run_reconstruct(cli::StageContext& context);

}  // namespace lwir::stages
