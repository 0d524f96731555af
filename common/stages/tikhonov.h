#pragma once
// Stage `tikhonov` (paper eq. 2, section 4.3 step 2): F* = V diag(s / (s^2 + mu)) U^T of F.h5,
// mu chosen by the reconstruction error on simulated noisy scenes (or GCV, or fixed), written as
// Fstar.h5 (recon/fstar_artifact.h).
#include "common/cli/stage_main.h"

namespace lwir::stages {

void run_tikhonov(cli::StageContext& context);

}  // namespace lwir::stages
