#pragma once
// Stage `mtf-compare`: the mask designs of a study (one run config each, with an `mtf` stage)
// compared by MTF against incidence angle, as paper Fig. 7, and the paper's claims checked on the
// numbers (common/analysis/mtf_comparison.h). Writes mtf_study.png (one panel per design and
// MTF50 against angle), mtf_study.csv, mtf_study.json and the manifest mtf_study.h5.
#include "common/cli/stage_main.h"

namespace lwir::stages {

void run_mtf_compare(cli::StageContext& context);

}  // namespace lwir::stages
