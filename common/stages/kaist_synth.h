#pragma once
// Stage `kaist-synth` (paper section 5.2): a lensless version of the KAIST multispectral
// pedestrian dataset. Per frame and crop: visible and LWIR crops resized to r x s, the LWIR crop
// imaged through F with sensor noise and reconstructed with U* (optionally F*), annotations mapped
// into the crop; then COCO JSON per split, a manifest and optional HDF5 packs. Incremental and
// resumable: finished frames are skipped, a changed config or input rebuilds (docs/kaist-synth.md).
#include <nlohmann/json.hpp>
#include <string>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"

namespace lwir::stages {

void run_kaist_synth(cli::StageContext& context);

}  // namespace lwir::stages
