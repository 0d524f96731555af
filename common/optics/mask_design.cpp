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
#include "common/optics/zone_plate.h"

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

constexpr std::uint16_t kNoOwner = 0x7FFF;
constexpr std::uint16_t kOwnerMask = 0x7FFF;
constexpr std::uint16_t kContestedFlag = 0x8000;
constexpr int kBinsPerHalfWave = 200;
constexpr int kBandRows = 32;

struct Raster {
  int width = 0, height = 0;
  double pitch = 0, left = 0, top = 0;  // mask coordinates of the raster's outer corner
  double x(int ix) const { return left + (ix + 0.5) * pitch; }
  double y(int iy) const { return top + (iy + 0.5) * pitch; }
  double pixel_area() const { return pitch * pitch; }
};

struct PixelBox {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // half-open
  bool intersects_rows(int row0, int row1) const { return y0 < row1 && row0 < y1; }
};

PixelBox box_of(const Raster& raster, double xmin, double xmax, double ymin, double ymax) {
  const auto first = [&](double v, double origin) {
    return static_cast<int>(std::ceil((v - origin) / raster.pitch - 0.5));
  };
  const auto last = [&](double v, double origin) {
    return static_cast<int>(std::floor((v - origin) / raster.pitch - 0.5)) + 1;
  };
  PixelBox box;
  box.x0 = std::clamp(first(xmin, raster.left), 0, raster.width);
  box.x1 = std::clamp(last(xmax, raster.left), 0, raster.width);
  box.y0 = std::clamp(first(ymin, raster.top), 0, raster.height);
  box.y1 = std::clamp(last(ymax, raster.top), 0, raster.height);
  return box;
}

struct Plate {
  ZonePlate optics;
  double cx, cy;
  PixelBox box;
  double limit;
  std::complex<double> field;              // current estimate of U(F)
  double open_area = 0;                    // open area it owns, um^2
  std::vector<std::complex<double>> bins;  // field by path-difference bin, over owned pixels
};

// Focused light of a plate: the power in its focal spot per unit incident intensity, um^2.
// An aperture of area A focusing to peak intensity |U|^2 I0 has an Airy spot of area ~ (lambda
// f)^2 / A, so P = |U|^2 (lambda f)^2 / A; a perfect lens gives P = A. Unlike sum |U|^2, this is
// about linear in the area a plate owns, so maximising it does not hand contested pixels to the
// already brightest plate.
double focused_light(std::complex<double> field, double open_area, double lambda_f) {
  return open_area > 0 ? std::norm(field) * lambda_f * lambda_f / open_area : 0.0;
}

PixelBox plate_box(const Raster& raster, const ZonePlate& optics, double cx, double cy) {
  const Ellipse e = optics.level_ellipse(optics.full_limit_um());
  const double c = std::cos(e.phi), s = std::sin(e.phi);
  const double hx = std::sqrt(e.a * e.a * c * c + e.b * e.b * s * s);
  const double hy = std::sqrt(e.a * e.a * s * s + e.b * e.b * c * c);
  return box_of(raster, cx + e.centre_x - hx, cx + e.centre_x + hx, cy + e.centre_y - hy,
                cy + e.centre_y + hy);
}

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

double total_focused_light(const std::vector<Plate>& plates, double lambda_f) {
  double total = 0;
  for (const auto& plate : plates) total += focused_light(plate.field, plate.open_area, lambda_f);
  return total;
}

std::complex<double> field_at_limit(const Plate& plate, double limit, double bin_width) {
  std::complex<double> field = 0;
  for (std::size_t bin = 0; bin < plate.bins.size(); ++bin) {
    if ((double(bin) + 0.5) * bin_width >= limit) break;
    field += plate.bins[bin];
  }
  return field;
}

// Zone-plate masks: the algorithm of docs/mask-design.md.
void design_zone_plates(const CameraGeometry& geometry, const MaskConfig& config,
                        const Raster& raster, MaskDesign& design) {
  const auto& g = geometry.config();
  auto& elements = design.elements;
  auto& report = design.report;
  if (elements.size() >= kNoOwner) throw RuntimeError("too many plates for the owner map");
  std::vector<Plate> plates;
  plates.reserve(elements.size());
  for (const auto& element : elements) {
    ZonePlate optics(element.axis, g.mask_distance_um, g.design_wavelength_um, g.max_zones);
    const PixelBox box = plate_box(raster, optics, element.centre_x_um, element.centre_y_um);
    plates.push_back(Plate{
        optics, element.centre_x_um, element.centre_y_um, box, optics.full_limit_um(), 0, 0, {}});
  }
  const int plate_count = static_cast<int>(plates.size());
  const double area = raster.pixel_area();
  std::vector<std::uint16_t> owner(std::size_t(raster.width) * raster.height, kNoOwner);
  const int bands = (raster.height + kBandRows - 1) / kBandRows;

  // Pass 1, ownership: inside its outer ellipse a pixel goes to the first plate (index order)
  // that reaches it; a pixel that a second plate reaches is flagged as contested.
  {
    logging::ProgressReporter progress("overlap map", std::uint64_t(bands), "bands");
#pragma omp parallel for schedule(dynamic)
    for (int band = 0; band < bands; ++band) {
      const int row0 = band * kBandRows, row1 = std::min(raster.height, row0 + kBandRows);
      for (int j = 0; j < plate_count; ++j) {
        const Plate& plate = plates[j];
        if (!plate.box.intersects_rows(row0, row1)) continue;
        const double full = plate.optics.full_limit_um();
        for (int iy = std::max(row0, plate.box.y0); iy < std::min(row1, plate.box.y1); ++iy) {
          const double y = raster.y(iy) - plate.cy;
          for (int ix = plate.box.x0; ix < plate.box.x1; ++ix) {
            if (plate.optics.path_difference_um(raster.x(ix) - plate.cx, y) >= full) continue;
            const std::uint64_t pixel = std::uint64_t(iy) * raster.width + ix;
            std::uint16_t& cell = owner[pixel];
            if (cell == kNoOwner)
              cell = static_cast<std::uint16_t>(j);
            else
              cell |= kContestedFlag;
          }
        }
      }
      progress.advance();
    }
  }

  // Pass 2: each plate's field alone and under first-come ownership; contested area.
  std::vector<double> intensity_alone(plate_count), light_alone(plate_count);
  const double lambda_f = g.design_wavelength_um * g.mask_distance_um;
  {
    logging::ProgressReporter progress("plate fields", std::uint64_t(plate_count), "plates");
#pragma omp parallel for schedule(dynamic)
    for (int j = 0; j < plate_count; ++j) {
      Plate& plate = plates[j];
      std::complex<double> alone = 0, owned = 0;
      std::size_t contested = 0, open_alone = 0, open_owned = 0;
      for (int iy = plate.box.y0; iy < plate.box.y1; ++iy) {
        const double y = raster.y(iy) - plate.cy;
        for (int ix = plate.box.x0; ix < plate.box.x1; ++ix) {
          const double x = raster.x(ix) - plate.cx;
          const double delta = plate.optics.path_difference_um(x, y);
          if (delta >= plate.limit) continue;
          const std::uint16_t cell = owner[std::uint64_t(iy) * raster.width + ix];
          if (cell & kContestedFlag) ++contested;
          if (!plate.optics.is_open(delta, plate.limit)) continue;
          const auto contribution = plate.optics.focal_contribution(x, y, area);
          alone += contribution;
          ++open_alone;
          if ((cell & kOwnerMask) == j) {
            owned += contribution;
            ++open_owned;
          }
        }
      }
      intensity_alone[j] = std::norm(alone);
      light_alone[j] = focused_light(alone, double(open_alone) * area, lambda_f);
      plate.field = owned;
      plate.open_area = double(open_owned) * area;
      elements[j].contested_area_um2 = double(contested) * area;
      progress.advance();
    }
  }
  report.total_focused_light_alone_mm2 =
      std::accumulate(light_alone.begin(), light_alone.end(), 0.0) * 1e-6;
  report.total_focused_light_first_come_mm2 = total_focused_light(plates, lambda_f) * 1e-6;
  for (const auto& element : elements)
    report.overlapping_elements += element.contested_area_um2 > 0;

  // Pass 3, greedy resolution: move a contested pixel to another claimant whenever that raises
  // the total focused light sum_j P_j (exact change, not a linearisation). Each move strictly
  // increases the total, so the result is never below the first-come assignment.
  {
    std::size_t contested_pixels = 0;
    for (std::uint16_t cell : owner) contested_pixels += (cell & kContestedFlag) != 0;
    report.contested_area_mm2 = double(contested_pixels) * area * 1e-6;
  }
  for (int sweep = 0; sweep < config.overlap_sweeps; ++sweep) {
    std::size_t moves = 0;
    logging::ProgressReporter progress(fmt::format("overlap sweep {}", sweep + 1),
                                       std::uint64_t(plate_count), "plates");
    // Sequential: each move changes the fields of two plates that later moves depend on.
    for (int k = 0; k < plate_count; ++k) {
      Plate& to = plates[k];
      for (int iy = to.box.y0; iy < to.box.y1; ++iy) {
        const double yk = raster.y(iy) - to.cy;
        for (int ix = to.box.x0; ix < to.box.x1; ++ix) {
          const std::uint64_t pixel = std::uint64_t(iy) * raster.width + ix;
          const std::uint16_t cell = owner[pixel];
          const int j = cell & kOwnerMask;
          if (!(cell & kContestedFlag) || j == k) continue;
          const double xk = raster.x(ix) - to.cx;
          const double delta_k = to.optics.path_difference_um(xk, yk);
          if (delta_k >= to.limit) continue;  // not a claimant
          Plate& from = plates[j];
          const double xj = raster.x(ix) - from.cx, yj = raster.y(iy) - from.cy;
          const bool open_k = to.optics.is_open(delta_k, to.limit);
          const bool open_j =
              from.optics.is_open(from.optics.path_difference_um(xj, yj), from.limit);
          const std::complex<double> gain_k =
              open_k ? to.optics.focal_contribution(xk, yk, area) : 0.0;
          const std::complex<double> loss_j =
              open_j ? from.optics.focal_contribution(xj, yj, area) : 0.0;
          const double area_k = open_k ? area : 0.0, area_j = open_j ? area : 0.0;
          const double before = focused_light(to.field, to.open_area, lambda_f) +
                                focused_light(from.field, from.open_area, lambda_f);
          const double after =
              focused_light(to.field + gain_k, to.open_area + area_k, lambda_f) +
              focused_light(from.field - loss_j, from.open_area - area_j, lambda_f);
          if (after > before * (1 + 1e-12)) {
            to.field += gain_k;
            to.open_area += area_k;
            from.field -= loss_j;
            from.open_area -= area_j;
            owner[pixel] = static_cast<std::uint16_t>(k) | kContestedFlag;
            ++moves;
          }
        }
      }
      progress.advance();
    }
    report.contested_pixels_reassigned += moves;
    if (moves == 0) break;
  }

  // Pass 4: field per path-difference bin over owned pixels, for the equalisation.
  const double bin_width = g.design_wavelength_um / 2 / kBinsPerHalfWave;
#pragma omp parallel for schedule(dynamic)
  for (int j = 0; j < plate_count; ++j) {
    Plate& plate = plates[j];
    plate.bins.assign(std::size_t(g.max_zones) * kBinsPerHalfWave, 0);
    std::complex<double> field = 0;
    for (int iy = plate.box.y0; iy < plate.box.y1; ++iy) {
      const double y = raster.y(iy) - plate.cy;
      for (int ix = plate.box.x0; ix < plate.box.x1; ++ix) {
        if ((owner[std::uint64_t(iy) * raster.width + ix] & kOwnerMask) != j) continue;
        const double x = raster.x(ix) - plate.cx;
        const double delta = plate.optics.path_difference_um(x, y);
        if (!plate.optics.is_open(delta, plate.limit)) continue;
        const auto contribution = plate.optics.focal_contribution(x, y, area);
        const auto bin = std::min(plate.bins.size() - 1, std::size_t(delta / bin_width));
        plate.bins[bin] += contribution;
        field += contribution;
      }
    }
    plate.field = field;
  }
  report.total_focused_light_resolved_mm2 = total_focused_light(plates, lambda_f) * 1e-6;

  // Equalisation (paper section 4.2): reduce bright plates by 0.1 zone width at a time.
  std::vector<int> steps(plate_count, 0);
  std::vector<double> intensity(plate_count);
  for (int j = 0; j < plate_count; ++j) intensity[j] = std::norm(plates[j].field);
  const std::vector<double> intensity_resolved = intensity;
  report.spread_before = spread_of(intensity);
  const auto reduce = [&](int j) {
    const int limit = std::min(config.max_reduction_steps, plates[j].optics.max_reductions());
    if (steps[j] >= limit) return false;
    ++steps[j];
    ++report.equalisation_steps;
    plates[j].limit = plates[j].optics.limit_after_reductions(steps[j]);
    plates[j].field = field_at_limit(plates[j], plates[j].limit, bin_width);
    intensity[j] = std::norm(plates[j].field);
    return true;
  };
  if (config.equalise && plate_count > 0 && config.equalise_rule == EqualiseRule::dimmest) {
    while (true) {
      const auto brightest = std::max_element(intensity.begin(), intensity.end());
      const auto dimmest = std::min_element(intensity.begin(), intensity.end());
      report.equalisation_target = config.equalise_max_over_min * *dimmest;
      if (*brightest <= report.equalisation_target) {
        report.equalisation_reached_tolerance = true;
        break;
      }
      // The brightest plate cannot shrink further: the rule stops on its cap.
      if (!reduce(int(brightest - intensity.begin()))) break;
    }
    report.plates_at_cap =
        std::size_t(std::count_if(intensity.begin(), intensity.end(), [&](double value) {
          return value > report.equalisation_target;
        }));
  } else if (config.equalise && plate_count > 0) {
    // The target is fixed by the resolved intensities, so the plates are independent.
    report.equalisation_target = config.equalise_max_over_percentile *
                                 percentile_of(intensity_resolved, config.equalise_percentile);
    for (int j = 0; j < plate_count; ++j) {
      while (intensity[j] > report.equalisation_target)
        if (!reduce(j)) {
          ++report.plates_at_cap;
          break;
        }
    }
    report.equalisation_reached_tolerance = report.plates_at_cap == 0;
  }
  report.plates_reduced =
      std::size_t(std::count_if(steps.begin(), steps.end(), [](int s) { return s > 0; }));
  report.spread_after = spread_of(intensity);

  // Pass 5, the raster: each pixel follows its owner's zones under the owner's final limit.
  std::vector<std::size_t> open_pixels(plate_count, 0);
#pragma omp parallel for schedule(dynamic)
  for (int band = 0; band < bands; ++band) {
    const int row0 = band * kBandRows, row1 = std::min(raster.height, row0 + kBandRows);
    std::vector<std::size_t> local(plate_count, 0);
    for (int j = 0; j < plate_count; ++j) {
      const Plate& plate = plates[j];
      if (!plate.box.intersects_rows(row0, row1)) continue;
      for (int iy = std::max(row0, plate.box.y0); iy < std::min(row1, plate.box.y1); ++iy) {
        const double y = raster.y(iy) - plate.cy;
        for (int ix = plate.box.x0; ix < plate.box.x1; ++ix) {
          const std::uint64_t pixel = std::uint64_t(iy) * raster.width + ix;
          if ((owner[pixel] & kOwnerMask) != j) continue;
          const double delta = plate.optics.path_difference_um(raster.x(ix) - plate.cx, y);
          if (plate.optics.is_open(delta, plate.limit)) {
            design.transmission[pixel] = 1;
            ++local[j];
          }
        }
      }
    }
#pragma omp critical
    for (int j = 0; j < plate_count; ++j) open_pixels[j] += local[j];
  }

  for (int j = 0; j < plate_count; ++j) {
    auto& element = elements[j];
    const Plate& plate = plates[j];
    element.reduction_steps = steps[j];
    element.outer_limit_um = plate.limit;
    element.zones = plate.optics.zone_of(plate.limit * (1 - 1e-12)) + 1;
    const Ellipse outer = plate.optics.level_ellipse(plate.limit);
    element.outer_a_um = outer.a;
    element.outer_b_um = outer.b;
    element.outer_phi_rad = outer.phi;
    element.intensity_alone = intensity_alone[j];
    element.intensity_resolved = intensity_resolved[j];
    element.intensity = intensity[j];
    element.open_area_um2 = double(open_pixels[j]) * area;
  }
  double light_final = 0;
  for (int j = 0; j < plate_count; ++j)
    light_final += focused_light(plates[j].field, elements[j].open_area_um2, lambda_f);
  report.total_focused_light_final_mm2 = light_final * 1e-6;
}

// Pinhole, binary and MURA masks: each open cell is a disc or the full cell; no overlaps.
void design_open_cells(const CameraGeometry& geometry, const MaskConfig& config,
                       const Raster& raster, MaskDesign& design) {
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
  Raster raster;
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
