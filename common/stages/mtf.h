#pragma once
// Stage `mtf`: MTF against incidence angle of this run's camera (paper Fig. 7): slanted-edge
// targets at each angle through F with the sensor noise, reconstructed with U*, measured by the
// ISO 12233 slanted-edge method (common/analysis/mtf_study.h). Writes mtf.h5 (table and curves),
// mtf.json, mtf.csv and mtf.png; `make -f Makefile.pipeline study-mtf` compares mask designs
// (docs/studies.md).
#include <nlohmann/json.hpp>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"

namespace lwir::stages {

// mtf.h5: the MTF table (points: direction, angle_deg, status, MTF50; docs/artifacts.md).
nlohmann::json read_mtf_table(const io::InputArtifact& input);

void run_mtf(cli::StageContext& context);

}  // namespace lwir::stages
