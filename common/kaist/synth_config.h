#pragma once
// The `kaist_synth` config section (docs/kaist-synth.md).
#include <string>
#include <vector>

#include "common/config/config_node.h"
#include "common/kaist/crop_annotations.h"

namespace lwir::kaist {

struct SynthConfig {
  // KAIST root; "" = this run's generated kaist-sample. The environment variable KAIST_ROOT
  // (`make KAIST_ROOT=...`) overrides it when the config is loaded (pipeline::load_config), so
  // it is part of the config slice.
  std::string kaist_root;
  std::string output_dir;                  // "" = artifacts/<run>/kaist-synth
  int train_stride = 2, test_stride = 20;  // the paper's every 2nd train and 20th test frame
  std::string frame_list;                  // a list file instead of the strides
  std::vector<double> crops;  // [left, top, width, height] * K in source pixels; empty = auto
  CropLabelRules rules;
  bool also_fstar = false;  // also write F* y reconstructions (lwir_lensless_fstar/)
  bool pack = false;        // one HDF5 pack per split [N][4][s][r]
  bool skip_bad = false;
  int batch = 64;  // frames per batch
  // `lwir_kelvin` [T0, T1]: the LWIR grey read as temperature, 0 = T0 and 255 = T1 (GreyKelvin);
  // empty (the default, read only when given): the grey is the scene value itself.
  std::vector<double> lwir_kelvin;
};
SynthConfig parse_synth_config(config::ConfigNode& node);

// The crops of a width x height frame: the configured ones, or by default two regions of the
// lower half with the sensor's aspect (height H/2, width H/2 * r/s) at the left and right edges
// (the paper's "two regions from the lower half"), rounded to whole pixels.
std::vector<CropRegion> frame_crops(const SynthConfig& config, int width, int height, int cells_x,
                                    int cells_y);

}  // namespace lwir::kaist
