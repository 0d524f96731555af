#include "common/analysis/misalignment_study.h"

#include <fmt/format.h>

#include <cmath>

#include "common/core/errors.h"
#include "common/io/atomic_file.h"
#include "common/io/hdf5_file.h"
#include "common/optics/imaging_matrix.h"
#include "common/optics/mask_roll.h"

namespace lwir::analysis {

MisalignmentConfig parse_misalignment_config(config::ConfigNode& node) {
  MisalignmentConfig config;
  if (node.has("offsets_um"))
    config.offsets_um = node.get_number_array("offsets_um", 0, 1e4, 1, 64);
  if (node.has("gap_changes_um"))
    config.gap_changes_um = node.get_number_array("gap_changes_um", -1e4, 1e4, 1, 64);
  if (node.has("rolls_deg")) config.rolls_deg = node.get_number_array("rolls_deg", 0, 45, 1, 64);
  config.tolerance_level = node.get_number("tolerance_level", 0, 1, 0.9);
  if (node.has("target_cells")) {
    const auto cells = node.get_number_array("target_cells", 3, 4096, 2, 2);
    for (double value : cells)
      if (value != std::floor(value))
        node.fail("target_cells", fmt::format("{} is not a whole number of cells", value));
    config.target_width = int(cells[0]);
    config.target_height = int(cells[1]);
  }
  node.finish();
  return config;
}

TargetPatch centred_patch(const MisalignmentConfig& config, int width, int height,
                          const std::string& config_file) {
  TargetPatch patch;
  patch.width = config.target_width > 0 ? config.target_width : width;
  patch.height = config.target_height > 0 ? config.target_height : height;
  if (patch.width > width || patch.height > height)
    throw ConfigError(fmt::format("{}: misalignment.target_cells {}x{} exceeds the {}x{} grid",
                                  config_file, patch.width, patch.height, width, height));
  patch.x0 = (width - patch.width) / 2;
  patch.y0 = (height - patch.height) / 2;
  for (int y = 0; y < patch.height; ++y)
    for (int x = 0; x < patch.width; ++x)
      patch.directions.push_back(std::uint64_t(patch.y0 + y) * std::uint64_t(width) +
                                 std::uint64_t(patch.x0 + x));
  return patch;
}

double first_crossing_below(const std::vector<double>& values, const std::vector<double>& scores,
                            double level) {
  for (std::size_t k = 1; k < scores.size(); ++k)
    if (scores[k] < level && scores[k - 1] >= level)
      return values[k - 1] +
             (values[k] - values[k - 1]) * (scores[k - 1] - level) / (scores[k - 1] - scores[k]);
  return 0;
}

}  // namespace lwir::analysis
