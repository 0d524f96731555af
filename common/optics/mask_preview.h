#pragma once
// PNG previews of a mask raster: the whole mask (area-averaged down to a viewable size) and a
// zoom of the centre-most and the corner-most elements side by side (paper Fig. 4).
#include <string>

#include "common/optics/mask_design.h"

namespace lwir::optics {

void write_mask_overview_png(const std::string& path, const MaskDesign& design, int max_width_px);
void write_mask_zoom_png(const std::string& path, const MaskDesign& design, int window_px);

}  // namespace lwir::optics
