#include "common/optics/as_built_record.h"

namespace lwir::optics {

AsBuiltRecord parse_as_built_record(config::ConfigNode& node) {
  AsBuiltRecord record;
  record.unit = node.get_string("unit");
  record.base_config = node.get_string("base_config");
  record.base_camera = node.get_string("base_camera");
  record.fitted = node.get_string("fitted");
  record.captures = node.get_string("captures");
  record.captures_sha256 = node.get_string("captures_sha256");
  record.calibration_artifact = node.get_string("calibration_artifact");
  record.calibration_sha256 = node.get_string("calibration_sha256");
  node.finish();
  return record;
}

}  // namespace lwir::optics
