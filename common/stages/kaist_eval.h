#pragma once
// Tool `kaist-eval` (not in the default DAG; `make -f Makefile.pipeline kaist-eval`): the KAIST /
// Caltech log-average miss rate of one or more detectors over the nine standard settings, on real
// KAIST annotations or on the lensless dataset's COCO ground truth (docs/kaist-eval.md). Writes
// kaist_eval.json, kaist_eval.csv, a miss-rate plot per setting and the kaist_eval.h5 manifest.
#include "common/cli/stage_main.h"

namespace lwir::stages {

void run_kaist_eval(cli::StageContext& context);

}  // namespace lwir::stages
