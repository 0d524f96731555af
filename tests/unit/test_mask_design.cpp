#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "common/core/errors.h"
#include "common/optics/mask_design.h"
#include "common/optics/zone_plate.h"
#include "common/ura/coded_aperture.h"

using namespace lwir;
using namespace lwir::optics;

namespace {

GeometryConfig demo_geometry() {
  GeometryConfig geometry;
  geometry.mask_distance_um = 765;
  return geometry;
}

// A pattern whose mosaic has exactly one open cell, at the mosaic centre.
ura::CodedAperture single_cell_pattern() {
  ura::CodedAperture aperture;
  aperture.family = ura::ApertureFamily::singer;
  aperture.width = 5;
  aperture.height = 3;
  aperture.pattern.assign(15, 0);
  aperture.pattern[0] = 1;
  aperture.decoder.assign(15, 0);
  return aperture;
}

}  // namespace

TEST_CASE("one element per open mosaic cell, axes along the average meaningful direction",
          "[mask]") {
  const auto aperture = ura::singer_ura(25, 31, 21);
  const CameraGeometry geometry(demo_geometry(), 31, 21);
  MaskConfig config;
  config.equalise = false;
  const auto design = design_mask(aperture, geometry, config);
  const auto cells = ura::mosaic(aperture);
  std::size_t open = 0;
  for (auto cell : cells) open += cell;
  CHECK(design.elements.size() == open);

  const int r = 31, s = 21;
  const double cell = geometry.cell_pitch_um(), z = geometry.config().mask_distance_um;
  for (const auto& element : design.elements) {
    // Grid directions under which the cell projects onto the sensor: ix in [r-1-mx, 2r-2-mx].
    const double low = std::max(0, r - 1 - element.cell_x);
    const double high = std::min(r - 1, 2 * r - 2 - element.cell_x);
    const double tangent_x = (0.5 * (low + high) - 0.5 * (r - 1)) * cell / z;
    const double low_y = std::max(0, s - 1 - element.cell_y);
    const double high_y = std::min(s - 1, 2 * s - 2 - element.cell_y);
    const double tangent_y = (0.5 * (low_y + high_y) - 0.5 * (s - 1)) * cell / z;
    CHECK(element.axis[0] / element.axis[2] == Approx(tangent_x).margin(1e-12));
    CHECK(element.axis[1] / element.axis[2] == Approx(tangent_y).margin(1e-12));
    // Left of the centre column light must travel right (+x) to reach the sensor, and so on.
    if (element.cell_x < r - 1) CHECK(element.axis[0] > 0);
    if (element.cell_x > r - 1) CHECK(element.axis[0] < 0);
    if (element.cell_x == r - 1) CHECK(element.axis[0] == 0);
    CHECK(element.focus_x_um == Approx(element.centre_x_um + z * tangent_x));
  }

  MaskConfig untuned = config;
  untuned.kind = optics::MaskKind::fzp_untuned;
  for (const auto& element : design_mask(aperture, geometry, untuned).elements)
    CHECK(element.axis == std::array<double, 3>{0, 0, 1});
}

TEST_CASE("overlap resolution never loses to first-come, and equalisation lowers the spread",
          "[mask]") {
  const auto aperture = ura::singer_ura(25, 31, 21);
  const CameraGeometry geometry(demo_geometry(), 31, 21);
  const auto design = design_mask(aperture, geometry, MaskConfig{});
  const auto& report = design.report;
  CHECK(report.overlapping_elements > 0);
  CHECK(report.total_focused_light_resolved_mm2 >= report.total_focused_light_first_come_mm2);
  CHECK(report.total_focused_light_resolved_mm2 > 1.2 * report.total_focused_light_first_come_mm2);
  CHECK(report.total_focused_light_resolved_mm2 <= report.total_focused_light_alone_mm2);
  CHECK(report.spread_after.max_over_min < report.spread_before.max_over_min);
  CHECK(report.spread_after.coefficient_of_variation <
        report.spread_before.coefficient_of_variation);
  CHECK(report.equalisation_steps > 0);
  std::size_t open = 0;
  for (auto value : design.transmission) open += value;
  double owned = 0;
  for (const auto& element : design.elements) owned += element.open_area_um2;
  CHECK(owned == Approx(double(open) * design.pitch_um * design.pitch_um));
}

TEST_CASE("an isolated plate: raster area and focal intensity against closed forms", "[mask]") {
  GeometryConfig g;
  g.pixel_pitch_um = 100;  // 300 um cells: the mask is 2.7 x 1.5 mm, wide enough for one plate
  g.mask_distance_um = 3200;
  g.raster_pitch_um = 0.5;
  const CameraGeometry geometry(g, 5, 3);
  MaskConfig config;
  const auto design = design_mask(single_cell_pattern(), geometry, config);
  REQUIRE(design.elements.size() == 1);
  const auto& plate = design.elements.front();
  CHECK(plate.axis == std::array<double, 3>{0, 0, 1});  // the centre cell looks straight down
  CHECK(plate.contested_area_um2 == 0);
  // Zones 1 and 3 open: pi (r1^2 + r3^2 - r2^2) = pi (2 lambda f + 1.5 lambda^2).
  const double lambda = g.design_wavelength_um, f = g.mask_distance_um;
  CHECK(plate.open_area_um2 ==
        Approx(std::numbers::pi * (2 * lambda * f + 1.5 * lambda * lambda)).epsilon(2e-3));
  CHECK(plate.intensity == Approx(16).epsilon(0.02));
  CHECK(design.report.spread_after.max_over_min == 1.0);
}

TEST_CASE("a lone plate of one zone: the central Fresnel zone alone gives |U|^2 = 4", "[mask]") {
  // Each open Fresnel zone adds 2 to the on-axis amplitude (in units of the incident one), so
  // zones 1 and 3 give 16 (the test above) and the first zone alone 4.
  GeometryConfig g;
  g.pixel_pitch_um = 100;
  g.mask_distance_um = 3200;
  g.raster_pitch_um = 0.5;
  g.max_zones = 1;
  const CameraGeometry geometry(g, 5, 3);
  const auto design = design_mask(single_cell_pattern(), geometry, MaskConfig{});
  REQUIRE(design.elements.size() == 1);
  const auto& plate = design.elements.front();
  CHECK(plate.intensity == Approx(4).epsilon(0.02));
  CHECK(plate.zones == 1);
  const double lambda = g.design_wavelength_um, f = g.mask_distance_um;
  CHECK(plate.open_area_um2 ==
        Approx(std::numbers::pi * (lambda * f + 0.25 * lambda * lambda)).epsilon(2e-3));
}

TEST_CASE("percentile_of: order statistics and linear interpolation between them", "[mask]") {
  CHECK(percentile_of({3, 1, 2}, 50) == 2);
  CHECK(percentile_of({4, 1, 3, 2}, 50) == 2.5);
  CHECK(percentile_of({4, 1, 3, 2}, 0) == 1);
  CHECK(percentile_of({4, 1, 3, 2}, 100) == 4);
  CHECK(percentile_of({0, 10}, 25) == 2.5);
  CHECK(percentile_of({}, 50) == 0);
}

namespace {

// The demo-like camera of the tests above: q = 25, 31 x 21 cells, mask at 765 um, 3-zone plates
// that overlap (every plate contests area with a neighbour).
MaskDesign overlapping_demo_mask(const MaskConfig& config) {
  const auto aperture = ura::singer_ura(25, 31, 21);
  const CameraGeometry geometry(demo_geometry(), 31, 21);
  return design_mask(aperture, geometry, config);
}

std::vector<double> intensities(const MaskDesign& design, double MaskElement::*field) {
  std::vector<double> values;
  for (const auto& element : design.elements) values.push_back(element.*field);
  return values;
}

}  // namespace

TEST_CASE("the percentile rule keeps the median plate's zones, the dimmest rule strips them",
          "[mask]") {
  MaskConfig off;
  off.equalise = false;
  const auto unequalised = overlapping_demo_mask(off);
  REQUIRE(unequalised.report.overlapping_elements > 0);

  const MaskConfig median;  // the default: plates above 1.2 x the median, each to it
  REQUIRE(median.equalise_rule == optics::EqualiseRule::percentile);
  const auto design = overlapping_demo_mask(median);
  const auto resolved = intensities(design, &MaskElement::intensity_resolved);
  CHECK(resolved == intensities(unequalised, &MaskElement::intensity));
  const double target = 1.2 * percentile_of(resolved, 50);
  CHECK(design.report.equalisation_target == Approx(target).epsilon(1e-12));
  CHECK(design.report.plates_at_cap == 0);
  CHECK(design.report.equalisation_reached_tolerance);
  std::size_t reduced = 0;
  for (const auto& element : design.elements) {
    if (element.intensity_resolved <= target) {
      // Plates at or below the target are not touched.
      CHECK(element.reduction_steps == 0);
      CHECK(element.intensity == element.intensity_resolved);
    } else {
      CHECK(element.reduction_steps > 0);
      CHECK(element.intensity <= target);
      ++reduced;
    }
    // No plate loses its outer open zone: its limit stays inside the third zone.
    CHECK(element.zones == 3);
    CHECK(element.reduction_steps < 10);
  }
  CHECK(design.report.plates_reduced == reduced);
  CHECK(reduced > 0);
  // The median plate keeps its outer open zone: more than the central zone's 4 on its own.
  CHECK(percentile_of(intensities(design, &MaskElement::intensity), 50) > 4.5);
  CHECK(design.report.total_focused_light_final_mm2 >
        0.85 * design.report.total_focused_light_resolved_mm2);
  CHECK(design.report.spread_after.coefficient_of_variation <
        design.report.spread_before.coefficient_of_variation);

  // The rule of sessions 1-13, kept by name: the target under the dimmest plate cannot be
  // reached, so the brightest plates are all cut to their whole outer zone and no plate ends
  // above the central zone of an intact plate (4).
  MaskConfig dimmest;
  dimmest.equalise_rule = optics::EqualiseRule::dimmest;
  const auto one_zone = overlapping_demo_mask(dimmest);
  CHECK_FALSE(one_zone.report.equalisation_reached_tolerance);
  CHECK(one_zone.report.plates_at_cap > 0);
  const auto final_one_zone = intensities(one_zone, &MaskElement::intensity);
  CHECK(*std::max_element(final_one_zone.begin(), final_one_zone.end()) <= 4.0 * 1.02);
  CHECK(one_zone.report.total_focused_light_final_mm2 <
        design.report.total_focused_light_final_mm2);
}

TEST_CASE("baseline masks: binary cells, pinholes", "[mask]") {
  const auto aperture = ura::singer_ura(25, 31, 21);
  const CameraGeometry geometry(demo_geometry(), 31, 21);
  MaskConfig binary;
  binary.kind = optics::MaskKind::binary;
  const auto blocking = design_mask(aperture, geometry, binary);
  std::size_t open = 0;
  for (auto value : blocking.transmission) open += value;
  const double cell = geometry.cell_pitch_um();
  CHECK(double(open) == Approx(double(blocking.elements.size()) * cell * cell));
  MaskConfig pinhole;
  pinhole.kind = optics::MaskKind::pinhole;
  pinhole.pinhole_diameter_um = 30;
  const auto pinholes = design_mask(aperture, geometry, pinhole);
  for (const auto& element : pinholes.elements)
    CHECK(element.open_area_um2 == Approx(std::numbers::pi * 15 * 15).epsilon(0.02));
  MaskConfig mura_kind;
  mura_kind.kind = optics::MaskKind::mura;
  CHECK_THROWS_AS(design_mask(aperture, geometry, mura_kind), lwir::InternalError);
  const auto mura = ura::mura(13);
  const CameraGeometry mura_geometry(demo_geometry(), 13, 13);
  const auto mura_mask = design_mask(mura, mura_geometry, mura_kind);
  std::size_t mura_open = 0;
  for (auto cell_value : ura::mosaic(mura)) mura_open += cell_value;
  CHECK(mura_mask.elements.size() == mura_open);
}

#include "common/optics/mask_roll.h"

TEST_CASE("rolling the mask raster: exact quarter turns, a roll and back loses only edges",
          "[mask]") {
  lwir::optics::MaskRaster raster;
  raster.width_px = raster.height_px = 64;
  raster.pitch_um = 1;
  raster.transmission.assign(64 * 64, 0);
  for (int y = 20; y < 30; ++y)
    for (int x = 10; x < 50; ++x) raster.transmission[std::size_t(y) * 64 + x] = 1;
  CHECK(lwir::optics::roll_mask(raster, 0).transmission == raster.transmission);
  // +90 degrees (counter-clockwise in x right, y down... as rotating (x, y) -> (-y, x) about the
  // centre): pixel (x, y) lands at (63 - y, x).
  const auto quarter = lwir::optics::roll_mask(raster, 90);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      REQUIRE(quarter.transmission[std::size_t(x) * 64 + (63 - y)] ==
              raster.transmission[std::size_t(y) * 64 + x]);
  // 1.5 degrees and back: the open area is kept to within the bar's perimeter pixels.
  const auto back = lwir::optics::roll_mask(lwir::optics::roll_mask(raster, 1.5), -1.5);
  int changed = 0, open = 0;
  for (std::size_t k = 0; k < raster.transmission.size(); ++k) {
    changed += back.transmission[k] != raster.transmission[k];
    open += raster.transmission[k];
  }
  CHECK(open == 400);
  CHECK(changed < 40);  // edge pixels only (perimeter 100)
}
