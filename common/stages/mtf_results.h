#pragma once
// A camera's MTF points as the stages that measure them write them (mtf, lens-mtf, mtf-compare):
// the table of NAME.json and of the artifact's `table`, the CSV, the curves and the edge sheet.
#include <nlohmann/json.hpp>
#include <string>

#include "common/analysis/mtf_study.h"
#include "common/cli/stage_main.h"
#include "common/stages/camera_mtf.h"

namespace lwir::stages {

// The table of mtf.json and of mtf.h5's `table` attribute.
nlohmann::json mtf_table(const CameraMtf& camera, const analysis::MtfStudyConfig& config);
// Writes a camera's points: NAME.json, NAME.csv, NAME.png (curves, one panel per decoder) and
// NAME_edges.png (the reconstructed targets) beside the stage's artifact, which it writes last
// (mtf, lens-mtf).
void write_mtf_results(cli::StageContext& context, const std::string& name, const CameraMtf& camera,
                       const analysis::MtfStudyConfig& config);

}  // namespace lwir::stages
