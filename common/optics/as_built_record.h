#pragma once
// What an as-built camera was calibrated from (`simulation.calibration`, written by calibrate;
// docs/calibration.md, "The as-built config"). Part of the simulation section, so F's config
// slice records it and a new calibration is a new F. Checked on every load by
// analysis/as_built_config.h.
#include <string>

#include "common/config/config_node.h"

namespace lwir::optics {

struct AsBuiltRecord {
  std::string unit;                  // names the calibrated unit (and its run directory)
  std::string base_config;           // the base config, relative to the as-built config
  std::string base_camera;           // the base's camera sections at calibration, canonical JSON
  std::string fitted;                // the simulation keys calibrate wrote, canonical JSON
  std::string captures;              // the captures folder, absolute
  std::string captures_sha256;       // of its captures.json
  std::string calibration_artifact;  // the calibrate.h5 of the fit, absolute
  std::string calibration_sha256;    // its sha256 when the config was written
};
AsBuiltRecord parse_as_built_record(config::ConfigNode& node);

}  // namespace lwir::optics
