#pragma once
// mask.h5: the transmission raster, the per-element table and the design report
// (schema in docs/artifacts.md).
#include <string>

#include "common/io/artifact.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/mask_design.h"

namespace lwir::optics {

void write_mask_artifact(const std::string& path, const MaskDesign& design,
                         const CameraGeometry& geometry, const MaskConfig& config,
                         io::Provenance provenance);

struct MaskRaster {
  int width_px = 0, height_px = 0;
  double pitch_um = 0;
  std::vector<std::uint8_t> transmission;
};
MaskRaster read_mask_raster(const io::InputArtifact& artifact);

// The report as JSON (also stored as the `report` attribute and logged by the stage).
std::string mask_report_json(const MaskReport& report);

}  // namespace lwir::optics
