#pragma once
// Stage `misalignment` (not in the default DAG: `make -f Makefile.pipeline study-misalignment`):
// CW-SSIM of reconstructions by the nominal U* of a camera assembled with a lateral mask shift, a
// gap change or a roll, against the nominal camera's, and the tolerance where it falls below 0.9
// (paper Fig. 10; docs/studies.md). Every perturbed F comes from the kirchhoff-sim simulator.
#include <nlohmann/json.hpp>
#include <string>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"

namespace lwir::stages {

void run_misalignment(cli::StageContext& context);

}  // namespace lwir::stages
