#pragma once
// Stage `kirchhoff-sim`: the imaging matrix F of the mask in mask.h5 (paper sections 3.3 and 4.4)
// by the fast exact angular-spectrum method, with checkpoints, shards, PSF previews, and chosen
// columns on demand (--directions).
#include "common/cli/stage_main.h"

namespace lwir::stages {

void run_kirchhoff_sim(cli::StageContext& context);

}  // namespace lwir::stages
