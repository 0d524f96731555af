#pragma once
// Zone-plate masks (docs/mask-design.md; paper section 4.2): one off-axis Fresnel zone plate per
// open cell of the mosaic, overlaps resolved pixel by pixel towards the most focused light, the
// plates equalised by cutting the bright ones, and the raster written. The passes are methods of
// one layout class (zone_plate_layout.cpp).
#include "common/optics/camera_geometry.h"
#include "common/optics/mask_design.h"
#include "common/optics/raster_grid.h"

namespace lwir::optics {

// Fills design.transmission and each element's outcome (zones, limits, intensities, areas) and
// design.report's overlap and equalisation figures; design.elements must hold the plates.
void design_zone_plates(const CameraGeometry& geometry, const MaskConfig& config,
                        const RasterGrid& raster, MaskDesign& design);

}  // namespace lwir::optics
