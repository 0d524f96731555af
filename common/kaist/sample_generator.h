#pragma once
// A small KAIST-layout sample for machines without KAIST: procedural thermal street scenes with
// annotated people (warm bodies on a cooler road and sky, a visible-light counterpart), in the
// dataset's exact formats (JPEG 640 x 512, bbGt version 3). Some frames hold an occluded person
// (with its visible-part box), a cyclist and a group (`people`), so every labelling rule is used.
#include <cstdint>
#include <string>
#include <vector>

#include "common/config/config_node.h"

namespace lwir::kaist {

// The `kaist_sample` section.
struct SampleConfig {
  std::vector<int> sets = {0, 3, 6, 9};  // one train day/night, one test day/night
  int videos_per_set = 1;
  int frames_per_video = 3;
  int width = 640, height = 512;
};
SampleConfig parse_sample_config(config::ConfigNode& node);

struct SampleSummary {
  int frames = 0, persons = 0, ignore_regions = 0;
};
// Writes root/images/... and root/annotations/... (atomic files); frames numbered I00001,
// I00003, ... so that KAIST's every-2nd-frame lists keep them.
SampleSummary write_kaist_sample(const std::string& root, const SampleConfig& config,
                                 std::uint64_t seed);

}  // namespace lwir::kaist
