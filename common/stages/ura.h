#pragma once
// Stage `ura`: builds the coded-aperture pattern (Singer URA folded by the CRT, or a MURA), checks
// its decoder is exact, and writes ura.h5 plus a PNG preview of the mosaic.
#include "common/cli/stage_main.h"

namespace lwir::stages {

void run_ura(cli::StageContext& context);

}  // namespace lwir::stages
