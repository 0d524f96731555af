#pragma once
// The mask rolled about the optical axis (the raster's centre) by an assembly error. Two
// resamplings of the raster:
// - nearest (the misalignment studies): each output pixel takes the transmission of the input
//   pixel under its centre rotated back; piecewise constant in the angle;
// - bilinear (calibrate, issue 27): each output pixel's open fraction is the bilinear
//   interpolation of the input's 0/1 transmissions at that point (MaskRaster::coverage), which
//   is continuous in the angle, as a fit of the roll needs. A thickness profile (a lens) is
//   rolled by nearest neighbour either way.
// The raster pitch (1 um) is far below the zone widths; pixels from outside the input are opaque.
#include <string>

#include "common/optics/mask_artifact.h"

namespace lwir::optics {

enum class RollResampling { nearest, bilinear };
// "nearest" / "bilinear"; std::invalid_argument otherwise.
RollResampling parse_roll_resampling(const std::string& name);
const char* roll_resampling_name(RollResampling resampling);

MaskRaster roll_mask(const MaskRaster& raster, double roll_deg,
                     RollResampling resampling = RollResampling::nearest);

}  // namespace lwir::optics
