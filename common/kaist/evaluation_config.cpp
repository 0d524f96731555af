#include "common/kaist/evaluation_config.h"

namespace lwir::kaist {

EvalConfig parse_eval_config(config::ConfigNode& node) {
  EvalConfig config;
  config.ground_truth = node.get_string("ground_truth");
  config.frame_list = node.get_string("frame_list", {}, "");
  config.detections = node.get_string_array("detections", 1, 32);
  config.names =
      node.has("names") ? node.get_string_array("names", 1, 32) : std::vector<std::string>{};
  if (!config.names.empty() && config.names.size() != config.detections.size())
    node.fail("names", "needs one name per detections entry");
  config.height_scale = node.get_number("height_scale", 0.0, 100.0, 0.0);
  config.border_margin = node.get_number("border_margin", -1.0, 1e4, -1.0);
  config.image_width = int(node.get_int("image_width", 0, 100000, 0));
  config.image_height = int(node.get_int("image_height", 0, 100000, 0));
  node.finish();
  return config;
}

}  // namespace lwir::kaist
