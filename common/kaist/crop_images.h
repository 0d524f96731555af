#pragma once
// A crop of a KAIST frame resized to the camera's r x s grid by exact area averaging (the
// anti-aliasing filter for downsampling; common/recon/image_quality.h).
#include <vector>

#include "common/io/image_io.h"
#include "common/kaist/crop_annotations.h"

namespace lwir::kaist {

// One channel of `image` inside `crop` (whole pixels), resized to out_width x out_height.
std::vector<double> crop_channel(const io::Image& image, int channel, const CropRegion& crop,
                                 int out_width, int out_height);

}  // namespace lwir::kaist
