#include "common/recon/reconstruct_config.h"

#include <fmt/format.h>

#include <cmath>

#include "common/config/config_enum.h"

namespace lwir::recon {

ReconstructConfig parse_reconstruct_config(config::ConfigNode& node) {
  ReconstructConfig config;
  config.input = node.get_string("input", {}, "");
  config.input_kind = config::get_enum(node, "input_kind", kFrameKindNames, FrameKind::binned);
  config.dataset = node.get_string("dataset", {}, "");
  if (!config.dataset.empty() && config.dataset.front() != '/')
    node.fail("dataset", "an HDF5 dataset path starts with '/'");
  config.method = config::get_enum(node, "method", kDecoderKindNames, DecoderKind::ustar);
  config.nuc_cold = node.get_string("nuc_cold", {}, "");
  config.nuc_hot = node.get_string("nuc_hot", {}, "");
  config.nuc_min_response = node.get_number("nuc_min_response", 0.0, 1.0, 0.2);
  config.saturation_level = node.get_number("saturation_level", 0.0, 1e12, 0.0);
  config.skip_bad = node.get_bool("skip_bad", false);
  config.batch = static_cast<int>(node.get_int("batch", 1, 100000, 64));
  node.finish();
  return config;
}

std::string frame_problem(const float* values, int width, int height, double saturation_level) {
  std::size_t not_finite = 0, saturated = 0;
  std::string first_bad;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float value = values[std::size_t(y) * width + x];
      const bool bad_value = !std::isfinite(value);
      const bool is_saturated = !bad_value && saturation_level > 0 && value >= saturation_level;
      if (!bad_value && !is_saturated) continue;
      (bad_value ? not_finite : saturated) += 1;
      if (first_bad.empty()) first_bad = fmt::format("first at x={}, y={}", x, y);
    }
  if (not_finite) return fmt::format("{} NaN or infinite pixel(s), {}", not_finite, first_bad);
  if (saturated)
    return fmt::format("{} saturated pixel(s) (>= {}), {}", saturated, saturation_level, first_bad);
  return "";
}

}  // namespace lwir::recon
