#pragma once
// calibrate.h5 (docs/artifacts.md), the artifact of stage `calibrate`; the one writer and reader,
// below the stages that read it (the report).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/io/artifact.h"

namespace lwir::schemas {

// calibrate.h5 (docs/artifacts.md): the JSON attribute `calibration` (as_built.json's content)
// and /captured, /fitted, /nominal [frames][height][width]: the NUC-corrected binned frames and
// a F + b at the fitted and at the nominal geometry.
struct CalibrationArtifact {
  nlohmann::json calibration;
  int width = 0, height = 0;
  std::vector<float> captured, fitted, nominal;
};
void write_calibration_artifact(const std::string& path, const CalibrationArtifact& artifact,
                                const io::Provenance& provenance);
nlohmann::json read_calibration(const io::InputArtifact& input);

}  // namespace lwir::schemas
