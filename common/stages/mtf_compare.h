#pragma once
// Stage `mtf-compare`: the mask designs of a study (one run config each, with an `mtf` stage)
// compared by MTF against incidence angle, as paper Fig. 7, and the paper's claims checked on the
// numbers (common/analysis/mtf_comparison.h). Writes mtf_study.png (one MTF panel per camera and
// decoder, a colour per angle), mtf50_against_angle.png (one panel per azimuth, a colour per
// camera, F* dashed), mtf_study.csv, mtf_study.json and the manifest mtf_study.h5.
#include <nlohmann/json.hpp>
#include <string>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"

namespace lwir::stages {

void run_mtf_compare(cli::StageContext& context);

}  // namespace lwir::stages
