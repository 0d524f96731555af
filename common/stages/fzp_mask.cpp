#include "common/stages/fzp_mask.h"

#include <libGDSII.h>

#include "common/core/errors.h"
#include "common/io/atomic_file.h"
#include "common/io/gdsii_writer.h"
#include "common/logging/log.h"
#include "common/optics/mask_artifact.h"
#include "common/optics/mask_preview.h"
#include "common/ura/ura_artifact.h"

namespace lwir::stages {
namespace {

// Writes the raster as GDSII rectangles (1 nm database unit) and reads it back with libGDSII:
// the polygon count and total area must match the raster exactly.
void write_and_verify_gdsii(const std::string& path, const optics::MaskDesign& design) {
  io::GdsLayout layout;
  layout.rectangles = io::raster_rectangles(design.transmission, design.width_px, design.height_px);
  const double nm_per_pixel = design.pitch_um * 1000;
  const double left_nm = -0.5 * design.width_px * nm_per_pixel;
  const double top_nm = -0.5 * design.height_px * nm_per_pixel;
  double expected_area_um2 = 0;
  for (auto& r : layout.rectangles) {
    expected_area_um2 +=
        double(r.x1 - r.x0) * double(r.y1 - r.y0) * design.pitch_um * design.pitch_um;
    r = {std::int32_t(std::lround(left_nm + r.x0 * nm_per_pixel)),
         std::int32_t(std::lround(top_nm + r.y0 * nm_per_pixel)),
         std::int32_t(std::lround(left_nm + r.x1 * nm_per_pixel)),
         std::int32_t(std::lround(top_nm + r.y1 * nm_per_pixel))};
  }
  io::write_gdsii(path, layout);

  libGDSII::GDSIIData data(path);
  if (data.ErrMsg) throw RuntimeError(path + ": GDSII read-back failed: " + *data.ErrMsg);
  const PolygonList polygons = data.GetPolygons(layout.layer);
  double area_um2 = 0;
  for (const auto& polygon : polygons) {
    const std::size_t vertices = polygon.size() / 2;
    double twice_area = 0;
    for (std::size_t i = 0; i < vertices; ++i) {
      const std::size_t k = (i + 1) % vertices;
      twice_area += polygon[2 * i] * polygon[2 * k + 1] - polygon[2 * k] * polygon[2 * i + 1];
    }
    area_um2 += std::abs(twice_area) / 2;
  }
  if (polygons.size() != layout.rectangles.size() ||
      std::abs(area_um2 - expected_area_um2) > 1e-6 * std::max(1.0, expected_area_um2))
    throw RuntimeError(fmt::format("{}: read back {} polygons / {:.6g} um^2, wrote {} / {:.6g}",
                                   path, polygons.size(), area_um2, layout.rectangles.size(),
                                   expected_area_um2));
  logging::log_info("GDSII: {} rectangles, {:.4f} mm^2 open, verified by reading back",
                    polygons.size(), area_um2 * 1e-6);
}

// What a lens maker takes for a rotationally symmetric Fresnel lens: the prescription (JSON) and
// its thickness against radius (CSV, one row per raster pitch), instead of a GDSII layout.
void write_lens_files(cli::StageContext& context, const optics::FresnelLens& lens,
                      double pitch_um) {
  io::write_text_atomically(context.side_output("lens_prescription.json"),
                            optics::fresnel_lens_json(lens).dump(1));
  std::string csv = "radius_um,thickness_um,sag_um\n";
  for (double r = 0; r <= 0.5 * lens.clear_aperture_um + 1e-9; r += pitch_um)
    csv += fmt::format("{:.4f},{:.6f},{:.6f}\n", r, lens.thickness_um(r), lens.sag_um(r));
  io::write_text_atomically(context.side_output("lens_profile.csv"), csv);
  logging::log_info(
      "Fresnel lens: f {} um, aperture {} um, {} grooves of {:.3f} um ({}): "
      "lens_prescription.json, lens_profile.csv",
      lens.focal_length_um, lens.clear_aperture_um,
      lens.groove_depth_um > 0
          ? int(std::floor(lens.sag_um(0.5 * lens.clear_aperture_um) / lens.groove_depth_um))
          : 0,
      lens.groove_depth_um, lens.material.name);
}

// The equalisation's effect per plate (issue 35): the median plate's zones and intensities, how
// many plates were cut and by how much, so a rule that strips the zones says so in the log.
void log_plate_summary(const optics::MaskDesign& design, const optics::MaskConfig& config,
                       const optics::GeometryConfig& geometry) {
  const auto& elements = design.elements;
  if (elements.empty()) return;
  std::vector<double> resolved, final_intensity, zones, steps_of_cut;
  std::size_t one_zone = 0;
  for (const auto& element : elements) {
    resolved.push_back(element.intensity_resolved);
    final_intensity.push_back(element.intensity);
    zones.push_back(element.zones);
    one_zone += element.zones <= 1;
    if (element.reduction_steps > 0) steps_of_cut.push_back(element.reduction_steps);
  }
  const auto& report = design.report;
  const std::string rule = !config.equalise ? "off"
                           : config.equalise_rule == optics::EqualiseRule::dimmest
                               ? fmt::format("dimmest, max/min {}", config.equalise_max_over_min)
                               : fmt::format("percentile {} x {}", config.equalise_percentile,
                                             config.equalise_max_over_percentile);
  logging::log_info(
      "equalisation ({}): target |U|^2 {:.3g}; {} of {} plates cut (median {} steps of 0.1 "
      "zone width, max {}), {} left above the target",
      rule, report.equalisation_target, steps_of_cut.size(), elements.size(),
      steps_of_cut.empty() ? 0.0 : optics::percentile_of(steps_of_cut, 50),
      steps_of_cut.empty() ? 0.0 : *std::max_element(steps_of_cut.begin(), steps_of_cut.end()),
      report.plates_at_cap);
  logging::log_info(
      "median plate: {} of {} zones, |U|^2 {:.3g} -> {:.3g} (an intact {}-zone plate alone: "
      "{}, its central zone alone: 4); {} plates left with only the central zone",
      optics::percentile_of(zones, 50), geometry.max_zones, optics::percentile_of(resolved, 50),
      optics::percentile_of(final_intensity, 50), geometry.max_zones,
      std::pow(2.0 * ((geometry.max_zones + 1) / 2), 2), one_zone);
}

}  // namespace

void run_fzp_mask(cli::StageContext& context) {
  auto geometry_node = context.section("geometry");
  auto mask_node = context.section("mask");
  const auto geometry_config = optics::parse_geometry_config(geometry_node);
  const auto mask_config = optics::parse_mask_config(mask_node);
  const auto aperture = ura::read_ura_artifact(context.open_input("ura"));
  if (mask_config.is_lens() && !aperture.single_aperture())
    throw ConfigError(fmt::format(
        "{}: mask.kind \"fresnel-lens\" needs ura.family \"single\" "
        "(one aperture on the axis), not \"{}\"",
        context.config().file_path(), name_of(aperture.family, ura::kApertureFamilyNames)));
  const optics::CameraGeometry geometry(geometry_config, aperture.width, aperture.height);
  logging::log_info(
      "{} mask over {}x{} cells: {:.1f} x {:.1f} mm, FOV {:.1f} x {:.1f} deg, raster "
      "{} um",
      mask_config.kind_name(), 2 * aperture.width - 1, 2 * aperture.height - 1,
      geometry.mask_width_um() / 1000, geometry.mask_height_um() / 1000,
      geometry.horizontal_fov_deg(), geometry.vertical_fov_deg(), geometry_config.raster_pitch_um);

  const auto design = optics::design_mask(aperture, geometry, mask_config);
  const auto& report = design.report;
  logging::log_info("{} elements, {} overlapping ({:.3f} mm^2 contested, {} pixels reassigned)",
                    report.elements, report.overlapping_elements, report.contested_area_mm2,
                    report.contested_pixels_reassigned);
  logging::log_info(
      "total focused light (mm^2): alone {:.4g}, first-come {:.4g}, resolved {:.4g}, "
      "final {:.4g}",
      report.total_focused_light_alone_mm2, report.total_focused_light_first_come_mm2,
      report.total_focused_light_resolved_mm2, report.total_focused_light_final_mm2);
  logging::log_info("spread max/min {:.3f} -> {:.3f}, CV {:.3f} -> {:.3f} ({} reduction steps{})",
                    report.spread_before.max_over_min, report.spread_after.max_over_min,
                    report.spread_before.coefficient_of_variation,
                    report.spread_after.coefficient_of_variation, report.equalisation_steps,
                    report.equalisation_reached_tolerance ? "" : "; tolerance not reached");
  if (mask_config.is_zone_plate()) log_plate_summary(design, mask_config, geometry_config);

  optics::write_mask_overview_png(context.side_output("mask_preview.png").string(), design, 2048);
  if (mask_config.is_lens()) {
    write_lens_files(context, mask_config.lens, design.pitch_um);
    optics::write_mask_artifact(context.output_path(context.stage().artifact).string(), design,
                                geometry, mask_config, context.provenance());
    return;
  }
  // A zoom window of four on-axis outer radii shows a whole plate and its neighbours.
  const double f = geometry_config.mask_distance_um, lambda = geometry_config.design_wavelength_um;
  const int zones = geometry_config.max_zones;
  const double outer_radius_um =
      std::sqrt(zones * lambda * f + zones * zones * lambda * lambda / 4);
  optics::write_mask_zoom_png(
      context.side_output("mask_zoom.png").string(), design,
      static_cast<int>(std::ceil(4 * outer_radius_um / geometry_config.raster_pitch_um)));
  write_and_verify_gdsii(context.side_output("mask.gds").string(), design);
  optics::write_mask_artifact(context.output_path(context.stage().artifact).string(), design,
                              geometry, mask_config, context.provenance());
}

}  // namespace lwir::stages
