#pragma once
// Stage `fzp-mask`: designs the mask (paper sections 3.1 and 4.2) from ura.h5 and the geometry,
// and writes mask.h5, PNG previews and a GDSII file for fabrication (checked by reading it back).
#include "common/cli/stage_main.h"

namespace lwir::stages {

void run_fzp_mask(cli::StageContext& context);

}  // namespace lwir::stages
