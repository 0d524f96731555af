#include "common/optics/mask_design.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>

#include "common/config/config_enum.h"
#include "common/core/errors.h"
#include "common/logging/progress.h"
#include "common/optics/mask_artifact.h"
#include "common/optics/raster_grid.h"
#include "common/optics/zone_plate.h"
#include "common/optics/zone_plate_layout.h"

namespace lwir::optics {

MaskConfig parse_mask_config(config::ConfigNode& node) {
  MaskConfig config;
  config.kind = config::get_enum(node, "kind", kMaskKindNames, MaskKind::fzp);
  if (config.kind == MaskKind::pinhole) {
    config.pinhole_diameter_um = node.get_number("pinhole_diameter_um", 0.0, 1e4, 0.0);
  } else {
    node.reject_if_present("pinhole_diameter_um", "only used when mask.kind is \"pinhole\"");
  }
  if (config.is_zone_plate()) {
    config.equalise = node.get_bool("equalise", true);
    config.equalise_rule =
        config::get_enum(node, "equalise_rule", kEqualiseRuleNames, EqualiseRule::percentile);
    if (config.equalise_rule == EqualiseRule::dimmest) {
      config.equalise_max_over_min = node.get_number("equalise_max_over_min", 1.0, 100.0, 1.2);
      for (const char* key : {"equalise_percentile", "equalise_max_over_percentile"})
        node.reject_if_present(key, "only used when mask.equalise_rule is \"percentile\"");
    } else {
      node.reject_if_present("equalise_max_over_min",
                             "only used when mask.equalise_rule is \"dimmest\"");
      config.equalise_percentile = node.get_number("equalise_percentile", 0.0, 100.0, 50.0);
      config.equalise_max_over_percentile =
          node.get_number("equalise_max_over_percentile", 1.0, 100.0, 1.2);
    }
    config.max_reduction_steps = static_cast<int>(node.get_int("max_reduction_steps", 0, 1000, 10));
    config.overlap_sweeps = static_cast<int>(node.get_int("overlap_sweeps", 0, 100, 3));
  } else {
    for (const char* key :
         {"equalise", "equalise_rule", "equalise_max_over_min", "equalise_percentile",
          "equalise_max_over_percentile", "max_reduction_steps", "overlap_sweeps"})
      node.reject_if_present(key, "only used for zone-plate masks (fzp, fzp-untuned)");
  }
  if (config.is_lens()) {
    node.reject_if_present("transmission",
                           "a fresnel-lens is a thickness profile of mask.material (mask.lens)");
    for (const char* key : {"etch_depth_um", "substrate_thickness_um"})
      node.reject_if_present(key, "only used when mask.transmission is \"phase\"");
    config.material = parse_material(node);
    auto lens_node = node.child("lens");
    config.lens = parse_fresnel_lens(lens_node, config.material);
    node.finish();
    return config;
  }
  node.reject_if_present("lens", "only used when mask.kind is \"fresnel-lens\"");
  // Read only when given, so that the slice of an amplitude mask stays what it was.
  if (node.has("transmission"))  // phase plates are zone plates
    config.transmission =
        *value_named(node.get_string("transmission", config.is_zone_plate()
                                                         ? all_names(kTransmissionNames)
                                                         : std::vector<std::string>{"amplitude"}),
                     kTransmissionNames);
  if (config.transmission == Transmission::phase) {
    config.material = parse_material(node);
    config.substrate_thickness_um = node.get_number("substrate_thickness_um", 1.0, 1e5, 500.0);
    config.etch_depth_um = node.get_number("etch_depth_um", 0.0, 1e4, 0.0);
    if (config.etch_depth_um >= config.substrate_thickness_um)
      throw ConfigError(fmt::format("{}: {} um is not less than substrate_thickness_um {} um",
                                    node.qualified("etch_depth_um"), config.etch_depth_um,
                                    config.substrate_thickness_um));
  } else {
    for (const char* key :
         {"material", "material_table", "etch_depth_um", "substrate_thickness_um"})
      node.reject_if_present(key, "only used when mask.transmission is \"phase\"");
  }
  node.finish();
  return config;
}

double percentile_of(std::vector<double> values, double percent) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double position = percent / 100 * double(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(values.size() - 1, below + 1);
  return values[below] + (position - double(below)) * (values[above] - values[below]);
}

SpreadStatistics spread_of(const std::vector<double>& values) {
  SpreadStatistics spread;
  if (values.empty()) return spread;
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  spread.max_over_min = *low > 0 ? *high / *low : INFINITY;
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
  double variance = 0;
  for (double value : values) variance += (value - mean) * (value - mean);
  variance /= double(values.size());
  spread.coefficient_of_variation = mean > 0 ? std::sqrt(variance) / mean : 0;
  return spread;
}

namespace {

std::array<double, 3> average_axis(const CameraGeometry& geometry, int mx, int my, bool tuned) {
  if (!tuned) return {0, 0, 1};
  const double tx = geometry.meaningful_tangents_x(mx).mean();
  const double ty = geometry.meaningful_tangents_y(my).mean();
  const double norm = std::sqrt(tx * tx + ty * ty + 1);
  return {tx / norm, ty / norm, 1 / norm};
}

std::vector<MaskElement> open_cell_elements(const ura::CodedAperture& aperture,
                                            const CameraGeometry& geometry, bool tuned) {
  const auto cells = ura::mosaic(aperture);
  const int mosaic_width = 2 * aperture.width - 1, mosaic_height = 2 * aperture.height - 1;
  const double f = geometry.config().mask_distance_um;
  std::vector<MaskElement> elements;
  for (int my = 0; my < mosaic_height; ++my)
    for (int mx = 0; mx < mosaic_width; ++mx) {
      if (!cells[std::size_t(my) * mosaic_width + mx]) continue;
      MaskElement element;
      element.cell_x = mx;
      element.cell_y = my;
      const auto centre = geometry.mosaic_cell_centre_um(mx, my);
      element.centre_x_um = centre[0];
      element.centre_y_um = centre[1];
      element.axis = average_axis(geometry, mx, my, tuned);
      element.focus_x_um = centre[0] + f * element.axis[0] / element.axis[2];
      element.focus_y_um = centre[1] + f * element.axis[1] / element.axis[2];
      elements.push_back(element);
    }
  return elements;
}

// Pinhole, binary and MURA masks: each open cell is a disc or the full cell; no overlaps.
void design_open_cells(const CameraGeometry& geometry, const MaskConfig& config,
                       const RasterGrid& raster, MaskDesign& design) {
  const auto& g = geometry.config();
  const double cell = geometry.cell_pitch_um();
  const double diameter = config.pinhole_diameter_um > 0 ? config.pinhole_diameter_um : cell;
  const double area = raster.pixel_area();
  std::vector<double> intensity;
  for (auto& element : design.elements) {
    const double half = config.kind == MaskKind::pinhole ? diameter / 2 : cell / 2;
    const PixelBox box = box_of(raster, element.centre_x_um - half, element.centre_x_um + half,
                                element.centre_y_um - half, element.centre_y_um + half);
    // Only the focal estimate uses the zone-plate optics: a "plate" of one open zone.
    const ZonePlate optics(element.axis, g.mask_distance_um, g.design_wavelength_um, 1);
    std::complex<double> field = 0;
    std::size_t open = 0;
    for (int iy = box.y0; iy < box.y1; ++iy)
      for (int ix = box.x0; ix < box.x1; ++ix) {
        const double x = raster.x(ix) - element.centre_x_um;
        const double y = raster.y(iy) - element.centre_y_um;
        if (config.kind == MaskKind::pinhole && x * x + y * y > half * half) continue;
        design.transmission[std::size_t(iy) * raster.width + ix] = 1;
        field += optics.focal_contribution(x, y, area);
        ++open;
      }
    element.open_area_um2 = double(open) * area;
    element.intensity_alone = element.intensity_resolved = element.intensity = std::norm(field);
    element.zones = 0;
    intensity.push_back(element.intensity);
  }
  auto& report = design.report;
  report.spread_before = report.spread_after = spread_of(intensity);
  const double lambda_f = g.design_wavelength_um * g.mask_distance_um;
  double light = 0;
  for (const auto& element : design.elements)
    light += element.open_area_um2 > 0
                 ? element.intensity * lambda_f * lambda_f / element.open_area_um2
                 : 0.0;
  report.total_focused_light_alone_mm2 = report.total_focused_light_first_come_mm2 =
      report.total_focused_light_resolved_mm2 = report.total_focused_light_final_mm2 = light * 1e-6;
  report.equalisation_reached_tolerance = true;
}

}  // namespace

namespace {

// The lens over the mosaic's one open cell (the optical axis): a raster just wide enough for its
// clear aperture, centred on the axis.
MaskDesign design_lens(const ura::CodedAperture& aperture, const CameraGeometry& geometry,
                       const MaskConfig& config) {
  MaskDesign design;
  design.pitch_um = geometry.config().raster_pitch_um;
  const int side = static_cast<int>(std::ceil(config.lens.clear_aperture_um / design.pitch_um));
  MaskRaster raster;
  raster.width_px = raster.height_px = side;
  raster.pitch_um = design.pitch_um;
  fill_fresnel_lens(config.lens, raster);
  design.width_px = design.height_px = side;
  design.transmission = std::move(raster.transmission);
  design.thickness_um = std::move(raster.thickness_um);
  design.elements = open_cell_elements(aperture, geometry, true);
  std::size_t open = 0;
  for (auto value : design.transmission) open += value;
  for (auto& element : design.elements) {
    element.open_area_um2 = double(open) * design.pitch_um * design.pitch_um;
    element.outer_limit_um = 0.5 * config.lens.clear_aperture_um;
    element.outer_a_um = element.outer_b_um = element.outer_limit_um;
  }
  design.report.elements = design.elements.size();
  design.report.equalisation_reached_tolerance = true;
  return design;
}

}  // namespace

MaskDesign design_mask(const ura::CodedAperture& aperture, const CameraGeometry& geometry,
                       const MaskConfig& config) {
  if ((config.kind == MaskKind::mura) != (aperture.family == ura::ApertureFamily::mura) ||
      (config.is_lens() && !aperture.single_aperture()))
    throw InternalError(fmt::format("mask kind {} does not fit a {} pattern", config.kind_name(),
                                    name_of(aperture.family, ura::kApertureFamilyNames)));
  if (config.is_lens()) {
    auto design = design_lens(aperture, geometry, config);
    std::size_t open = 0;
    for (auto value : design.transmission) open += value;
    design.report.open_fraction = double(open) / double(design.transmission.size());
    return design;
  }
  MaskDesign design;
  design.pitch_um = geometry.config().raster_pitch_um;
  RasterGrid raster;
  raster.pitch = design.pitch_um;
  raster.width = geometry.mask_raster_width_px();
  raster.height = geometry.mask_raster_height_px();
  raster.left = -0.5 * raster.width * raster.pitch;
  raster.top = -0.5 * raster.height * raster.pitch;
  design.width_px = raster.width;
  design.height_px = raster.height;
  design.transmission.assign(std::size_t(raster.width) * raster.height, 0);
  // Every kind but fzp-untuned points its elements along the cell's average direction (for
  // pinholes and open cells only the focal estimate uses it).
  design.elements = open_cell_elements(aperture, geometry, config.kind != MaskKind::fzp_untuned);
  design.report.elements = design.elements.size();
  if (config.is_zone_plate())
    design_zone_plates(geometry, config, raster, design);
  else
    design_open_cells(geometry, config, raster, design);
  std::size_t open = 0;
  for (auto value : design.transmission) open += value;
  design.report.open_fraction = double(open) / double(design.transmission.size());
  return design;
}

}  // namespace lwir::optics
