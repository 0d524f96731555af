#pragma once
// The `mask` config section and the mask designer: turns the coded-aperture mosaic into a binary
// transmission raster. Kinds (paper Fig. 2 and 7):
//   fzp          one off-axis Fresnel zone plate per open cell, axis along the cell's average
//                meaningful direction (paper section 3.1), overlaps resolved greedily,
//                brightest plates reduced until the focal intensities are even (section 4.2);
//   fzp-untuned  the same plates with every axis normal to the mask;
//   pinhole      a round pinhole per open cell;
//   binary, mura the open cells fully open (a blocking URA, or a blocking MURA);
//   fresnel-lens a thin refractive Fresnel lens (a thickness profile, common/optics/fresnel_lens.h)
//                over the single aperture of ura.family "single": a lens camera, the sensor at
//                mask_distance_um (its focal plane when focused).
// Raster pixel (ix, iy) has its centre at ((ix + 0.5) p - W/2, (iy + 0.5) p - H/2) um, with W x H
// the mosaic size and p the raster pitch.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/config/config_node.h"
#include "common/core/named_enum.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/fresnel_lens.h"
#include "common/optics/material.h"
#include "common/ura/coded_aperture.h"

namespace lwir::optics {

enum class MaskKind { fzp, fzp_untuned, pinhole, binary, mura, fresnel_lens };
inline constexpr EnumNames<MaskKind, 6> kMaskKindNames{{{MaskKind::fzp, "fzp"},
                                                        {MaskKind::fzp_untuned, "fzp-untuned"},
                                                        {MaskKind::pinhole, "pinhole"},
                                                        {MaskKind::binary, "binary"},
                                                        {MaskKind::mura, "mura"},
                                                        {MaskKind::fresnel_lens, "fresnel-lens"}}};
enum class EqualiseRule { percentile, dimmest };
inline constexpr EnumNames<EqualiseRule, 2> kEqualiseRuleNames{
    {{EqualiseRule::percentile, "percentile"}, {EqualiseRule::dimmest, "dimmest"}}};
enum class Transmission { amplitude, phase };
inline constexpr EnumNames<Transmission, 2> kTransmissionNames{
    {{Transmission::amplitude, "amplitude"}, {Transmission::phase, "phase"}}};

struct MaskConfig {
  MaskKind kind = MaskKind::fzp;
  double pinhole_diameter_um = 0;  // 0: the cell pitch
  bool equalise = true;
  // Which plates the equalisation reduces (docs/mask-design.md, "Equalisation rules"):
  //   "percentile"  (the default) every plate brighter than equalise_max_over_percentile x the
  //                 equalise_percentile-th percentile of the plates' intensities after overlap
  //                 resolution, each until it is no brighter than that target or at its cap;
  //   "dimmest"     the brightest plate, one step at a time, until brightest <=
  //                 equalise_max_over_min x the dimmest (the rule of sessions 1-13; on masks whose
  //                 overlaps cripple some plates it runs every bright plate down to its cap: the
  //                 one-zone mask).
  EqualiseRule equalise_rule = EqualiseRule::percentile;
  double equalise_max_over_min = 1.2;
  double equalise_percentile = 50;
  double equalise_max_over_percentile = 1.2;
  int max_reduction_steps = 10;  // one outer zone
  int overlap_sweeps = 3;
  // "amplitude" (the raster's 1-pixels open, the rest opaque) or, for zone plates, "phase": a
  // plate of `material` whose 1-pixels are etched etch_depth_um deep (0: the depth of a pi step
  // at the design wavelength), common/optics/mask_transmission.h.
  Transmission transmission = Transmission::amplitude;
  Material material;
  double etch_depth_um = 0;
  double substrate_thickness_um = 500;
  FresnelLens lens;  // kind fresnel-lens: the `lens` subsection, of `material`

  bool is_lens() const { return kind == MaskKind::fresnel_lens; }
  bool is_zone_plate() const { return kind == MaskKind::fzp || kind == MaskKind::fzp_untuned; }
  std::string kind_name() const { return name_of(kind, kMaskKindNames); }
};

MaskConfig parse_mask_config(config::ConfigNode& node);

// One open mosaic cell and what was made of it.
struct MaskElement {
  int cell_x = 0, cell_y = 0;               // mosaic cell
  double centre_x_um = 0, centre_y_um = 0;  // chief point on the mask
  double focus_x_um = 0, focus_y_um = 0;    // design focus on the sensor plane
  std::array<double, 3> axis{0, 0, 1};      // unit propagation direction it focuses
  int zones = 0;                            // zones (open or closed) inside the final outer limit
  int reduction_steps = 0;                  // equalisation steps of 0.1 zone width
  double outer_limit_um = 0;                // final outer limit on the path difference
  double outer_a_um = 0, outer_b_um = 0, outer_phi_rad = 0;  // ellipse of that limit
  double intensity_alone = 0;     // |U(F)|^2 / I0 of the plate on its own
  double intensity_resolved = 0;  // after overlap resolution
  double intensity = 0;           // final (after equalisation)
  double contested_area_um2 = 0;  // area also claimed by other plates
  double open_area_um2 = 0;       // open raster area it owns in the final mask
};

struct SpreadStatistics {
  double max_over_min = 0;
  double coefficient_of_variation = 0;
};
SpreadStatistics spread_of(const std::vector<double>& values);
// The percent-th percentile of values (linear between order statistics; 50: the median).
double percentile_of(std::vector<double> values, double percent);

struct MaskReport {
  std::size_t elements = 0;
  std::size_t overlapping_elements = 0;
  double contested_area_mm2 = 0;
  std::size_t contested_pixels_reassigned = 0;
  // Total focused light (sum over plates of |U|^2 (lambda f)^2 / A, mm^2; see mask_design.cpp):
  double total_focused_light_alone_mm2 = 0;       // each plate with no neighbours
  double total_focused_light_first_come_mm2 = 0;  // contested pixels to the lowest-index plate
  double total_focused_light_resolved_mm2 = 0;    // after the greedy resolution
  double total_focused_light_final_mm2 = 0;       // after equalisation
  SpreadStatistics spread_before, spread_after;
  int equalisation_steps = 0;
  bool equalisation_reached_tolerance = false;
  double equalisation_target = 0;  // |U|^2 / I0 the rule reduced towards (0: not equalised)
  std::size_t plates_reduced = 0;  // plates with at least one reduction step
  std::size_t plates_at_cap = 0;   // plates left above the target when the rule stopped
  double open_fraction = 0;
};

struct MaskDesign {
  int width_px = 0, height_px = 0;
  double pitch_um = 0;
  std::vector<std::uint8_t> transmission;  // [height_px][width_px], 1 = open
  std::vector<float> thickness_um;         // [height_px][width_px] of a lens, else empty
  std::vector<MaskElement> elements;
  MaskReport report;
};

MaskDesign design_mask(const ura::CodedAperture& aperture, const CameraGeometry& geometry,
                       const MaskConfig& config);

}  // namespace lwir::optics
