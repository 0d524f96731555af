#pragma once
// Stage `bfgs-fit` (paper eqs. 3-4, section 4.3 step 4): the fast decoder
// U* = sum_m diag(alpha_m) G_m diag(beta_m) + u v^T fitted to F* with L-BFGS, and its quality
// report (U^-1, U*, F* on simulated and real scenes). Its artifact ustar.h5:
// recon/ustar_artifact.h.
#include "common/cli/stage_main.h"

namespace lwir::stages {

void run_bfgs_fit(cli::StageContext& context);

}  // namespace lwir::stages
