#pragma once
// Stage `design-study` (not in the default DAG: `make -f Makefile.pipeline study-design`): the mask
// designs of a study compared from columns of F on demand, at any scale (paper Fig. 7; docs/
// studies.md): optics per angle (focal-spot power, background, modulation, spot fraction) and the
// optics-limited MTF per angle (oracle-support Tikhonov on the patch's columns), with the paper's
// claims judged on those numbers. No design needs its whole F.
#include <nlohmann/json.hpp>
#include <string>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"

namespace lwir::stages {

void run_design_study(cli::StageContext& context);

}  // namespace lwir::stages
