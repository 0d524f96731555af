#include "common/kaist/synth_config.h"

#include <fmt/format.h>

#include <cmath>

#include "common/core/errors.h"

namespace lwir::kaist {

SynthConfig parse_synth_config(config::ConfigNode& node) {
  SynthConfig config;
  config.kaist_root = node.get_string("kaist_root", {}, "");
  config.output_dir = node.get_string("output_dir", {}, "");
  config.train_stride = int(node.get_int("train_stride", 1, 100000, 2));
  config.test_stride = int(node.get_int("test_stride", 1, 100000, 20));
  config.frame_list = node.get_string("frame_list", {}, "");
  if (node.has("crops")) {
    config.crops = node.get_number_array("crops", 0, 1e5, 4, 400);
    if (config.crops.size() % 4 != 0)
      node.fail("crops", "a flat list of [left, top, width, height] per crop (a multiple of 4)");
    for (std::size_t k = 0; k < config.crops.size(); k += 4)
      if (config.crops[k + 2] < 1 || config.crops[k + 3] < 1)
        node.fail("crops", fmt::format("crop {} has an empty width or height", k / 4));
  }
  if (node.has("lwir_kelvin")) {
    config.lwir_kelvin = node.get_number_array("lwir_kelvin", 100, 1000, 2, 2);
    if (!(config.lwir_kelvin[1] > config.lwir_kelvin[0]))
      node.fail("lwir_kelvin", fmt::format("[{}, {}]: grey 255 must be the warmer (T1 > T0)",
                                           config.lwir_kelvin[0], config.lwir_kelvin[1]));
  }
  config.rules.min_inside_fraction = node.get_number("min_inside_fraction", 0.0, 1.0, 0.5);
  config.rules.occluded_fraction = node.get_number("occluded_fraction", 0.0, 1.0, 0.6);
  config.also_fstar = node.get_bool("also_fstar", false);
  config.pack = node.get_bool("pack", false);
  config.skip_bad = node.get_bool("skip_bad", false);
  config.batch = int(node.get_int("batch", 1, 100000, 64));
  node.finish();
  return config;
}

std::vector<CropRegion> frame_crops(const SynthConfig& config, int width, int height, int cells_x,
                                    int cells_y) {
  std::vector<CropRegion> crops;
  if (!config.crops.empty()) {
    for (std::size_t k = 0; k < config.crops.size(); k += 4) {
      const CropRegion crop{config.crops[k], config.crops[k + 1], config.crops[k + 2],
                            config.crops[k + 3]};
      if (crop.left + crop.width > width || crop.top + crop.height > height)
        throw RuntimeError(
            fmt::format("kaist_synth.crops: crop {} ({} {} {} {}) exceeds the {}x{} frame", k / 4,
                        crop.left, crop.top, crop.width, crop.height, width, height));
      crops.push_back(crop);
    }
    return crops;
  }
  const double crop_height = std::floor(height / 2.0);
  const double crop_width = std::min(double(width), std::round(crop_height * cells_x / cells_y));
  crops.push_back({0, height - crop_height, crop_width, crop_height});
  crops.push_back({width - crop_width, height - crop_height, crop_width, crop_height});
  return crops;
}

}  // namespace lwir::kaist
