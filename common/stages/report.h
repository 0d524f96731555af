#pragma once
// Stage `report`: a self-contained HTML report of one run (artifacts/<run>/report/index.html and
// the images it shows): camera and mask, PSFs, the mu sweep, the U* fit and reconstruction
// quality, MTF against angle, the studies when they were run, the synthetic KAIST sample and the
// run times of every stage. `make -f Makefile.pipeline report` runs the pipeline first.
#include "common/cli/stage_main.h"

namespace lwir::stages {

void run_report(cli::StageContext& context);

}  // namespace lwir::stages
