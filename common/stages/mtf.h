#pragma once
// Stage `mtf`: MTF against incidence angle of this run's camera (paper Fig. 7): slanted-edge
// targets at each angle through F with the sensor noise, reconstructed with U* (or F*, or the
// direct decoder of a lens camera: mtf.decoder), measured by the
// ISO 12233 slanted-edge method (common/analysis/mtf_study.h). Writes mtf.h5 (table and curves),
// mtf.json, mtf.csv and mtf.png; `make -f Makefile.pipeline study-mtf` compares mask designs
// (docs/studies.md).
#include "common/cli/stage_main.h"

namespace lwir::stages {

void run_mtf(cli::StageContext& context);

}  // namespace lwir::stages
