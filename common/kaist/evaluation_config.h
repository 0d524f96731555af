#pragma once
// The `kaist_eval` config section of the kaist-eval tool (docs/kaist-eval.md).
#include <string>
#include <vector>

#include "common/config/config_node.h"

namespace lwir::kaist {

struct EvalConfig {
  std::string ground_truth;  // bbGt directory (nested or flat) or a COCO ground-truth JSON
  std::string frame_list;    // for a bbGt directory
  std::vector<std::string> detections, names;
  double height_scale = 0;    // 0: 1 for bbGt, image height / 256 for COCO (lower-half crops)
  double border_margin = -1;  // -1: 5 x height_scale
  int image_width = 0, image_height = 0;  // 0: 640 x 512, or from the COCO images
};

EvalConfig parse_eval_config(config::ConfigNode& node);

}  // namespace lwir::kaist
