#pragma once
// Stage `calibrate` (not in the default DAG: `make -f Makefile.pipeline calibrate CAPTURES=DIR`;
// docs/calibration.md): the camera as it was assembled, fitted to captured frames of a point
// source (analysis/assembly_fit.h), written as calibrate.h5, as_built.json, the figure of captured
// against simulated frames, and <run>-as-built.json, a config that extends the run's with the
// fitted geometry (make CONFIG=<it> bfgs-fit builds the as-built F, F* and U*). With
// `--make-captures DIR` it writes instead the synthetic captures of the camera perturbed by
// calibrate.synthetic.truth, through the bolometer's raw-frame model (calibrate_captures.h).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"

namespace lwir::stages {

void run_calibrate(cli::StageContext& context);

}  // namespace lwir::stages
