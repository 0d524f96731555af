#pragma once
// mask.h5: the transmission raster, the per-element table and the design report
// (schema in docs/artifacts.md).
#include <string>

#include "common/io/artifact.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/mask_design.h"
#include "common/optics/mask_transmission.h"

namespace lwir::optics {

void write_mask_artifact(const std::string& path, const MaskDesign& design,
                         const CameraGeometry& geometry, const MaskConfig& config,
                         io::Provenance provenance);

struct MaskRaster {
  int width_px = 0, height_px = 0;
  double pitch_um = 0;
  std::vector<std::uint8_t> transmission;
  MaskTransmission model;  // what a 0 and a 1 pixel transmit per wavelength (default: amplitude)
  std::vector<float> thickness_um;  // [height][width] for a profile (model.profile), else empty
  // [height][width] open fraction of each pixel of a raster resampled continuously (a bilinear
  // roll, mask_roll.h), read instead of `transmission` by the simulator; else empty.
  std::vector<float> coverage;
};
MaskRaster read_mask_raster(const io::InputArtifact& artifact);

// The phase element a config describes, for `geometry` (its design wavelength sets the default
// etch depth); amplitude for an amplitude mask.
MaskTransmission mask_transmission(const MaskConfig& config, const CameraGeometry& geometry);

// What mask.h5 says about the camera, without the raster (for the report).
struct MaskSummary {
  std::string kind;
  double mask_distance_um = 0, cell_pitch_um = 0, mask_width_um = 0, mask_height_um = 0;
  double horizontal_fov_deg = 0, vertical_fov_deg = 0;
  std::string transmission;  // empty: amplitude; else e.g. "silicon phase 2.07 um" (etch depth)
  // The kind, and the transmission when it is not amplitude: "fzp (silicon phase 2.07 um)" (no
  // commas: it is a CSV field).
  std::string design_label() const;
};
MaskSummary read_mask_summary(const io::InputArtifact& artifact);

// The elements' design foci on the sensor plane, focus_um [elements][2] (x, y), and their unit
// axes, axis [elements][3] (for the design study's optics figures).
struct MaskFoci {
  std::vector<double> focus_um, axis;
  std::size_t count() const { return axis.size() / 3; }
};
MaskFoci read_mask_foci(const io::InputArtifact& artifact);

// The report as JSON (also stored as the `report` attribute and logged by the stage).
std::string mask_report_json(const MaskReport& report);

}  // namespace lwir::optics
