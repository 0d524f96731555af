#pragma once
// The mask rolled about the optical axis (the raster's centre) by an assembly error, for the
// misalignment studies: each output raster pixel takes the transmission of the input pixel
// under its centre rotated back (nearest neighbour; the raster pitch, 1 um, is far below the
// zone widths). Pixels that come from outside the input are opaque.
#include "common/optics/mask_artifact.h"

namespace lwir::optics {

MaskRaster roll_mask(const MaskRaster& raster, double roll_deg);

}  // namespace lwir::optics
