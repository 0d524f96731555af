#include "common/optics/zone_plate_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numeric>
#include <vector>

#include "common/core/errors.h"
#include "common/logging/progress.h"
#include "common/optics/zone_plate.h"

namespace lwir::optics {
namespace {

constexpr std::uint16_t kNoOwner = 0x7FFF;
constexpr std::uint16_t kOwnerMask = 0x7FFF;
constexpr std::uint16_t kContestedFlag = 0x8000;
constexpr int kBinsPerHalfWave = 200;
constexpr int kBandRows = 32;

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

PixelBox plate_box(const RasterGrid& raster, const ZonePlate& optics, double cx, double cy) {
  const Ellipse e = optics.level_ellipse(optics.full_limit_um());
  const double c = std::cos(e.phi), s = std::sin(e.phi);
  const double hx = std::sqrt(e.a * e.a * c * c + e.b * e.b * s * s);
  const double hy = std::sqrt(e.a * e.a * s * s + e.b * e.b * c * c);
  return box_of(raster, cx + e.centre_x - hx, cx + e.centre_x + hx, cy + e.centre_y - hy,
                cy + e.centre_y + hy);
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

// The zone-plate designer of docs/mask-design.md: each pass a method, run in order by
// design_zone_plates. The state between passes: the plates, the owner map, the equalisation.
class ZonePlateLayout {
 public:
  ZonePlateLayout(const CameraGeometry& geometry, const MaskConfig& config,
                  const RasterGrid& raster, MaskDesign& design);
  void assign_first_come();     // pass 1: who owns each pixel first, which pixels are contested
  void measure_plate_fields();  // pass 2: each plate's focal field alone and as first owner
  void resolve_overlaps();      // pass 3: contested pixels moved while the focused light grows
  void bin_owned_fields();      // pass 4: each plate's field by path-difference bin
  void equalise();              // paper section 4.2: bright plates cut by 0.1 zone width
  void write_raster();          // pass 5: the transmission
  void record_elements();       // what each element became

 private:
  bool reduce(int j);

  const GeometryConfig& g_;
  const MaskConfig& config_;
  const RasterGrid& raster_;
  MaskDesign& design_;
  std::vector<MaskElement>& elements_;
  MaskReport& report_;
  std::vector<Plate> plates_;
  int plate_count_ = 0, bands_ = 0;
  double area_ = 0, lambda_f_ = 0, bin_width_ = 0;
  std::vector<std::uint16_t> owner_;
  std::vector<double> intensity_alone_, light_alone_, intensity_, intensity_resolved_;
  std::vector<int> steps_;
  std::vector<std::size_t> open_pixels_;
};

ZonePlateLayout::ZonePlateLayout(const CameraGeometry& geometry, const MaskConfig& config,
                                 const RasterGrid& raster, MaskDesign& design)
    : g_(geometry.config()),
      config_(config),
      raster_(raster),
      design_(design),
      elements_(design.elements),
      report_(design.report) {
  if (elements_.size() >= kNoOwner) throw RuntimeError("too many plates for the owner map");
  plates_.reserve(elements_.size());
  for (const auto& element : elements_) {
    ZonePlate optics(element.axis, g_.mask_distance_um, g_.design_wavelength_um, g_.max_zones);
    const PixelBox box = plate_box(raster_, optics, element.centre_x_um, element.centre_y_um);
    plates_.push_back(Plate{
        optics, element.centre_x_um, element.centre_y_um, box, optics.full_limit_um(), 0, 0, {}});
  }
  plate_count_ = static_cast<int>(plates_.size());
  area_ = raster_.pixel_area();
  owner_.assign(std::size_t(raster_.width) * raster_.height, kNoOwner);
  bands_ = (raster_.height + kBandRows - 1) / kBandRows;
  lambda_f_ = g_.design_wavelength_um * g_.mask_distance_um;
  bin_width_ = g_.design_wavelength_um / 2 / kBinsPerHalfWave;
  intensity_alone_.assign(std::size_t(plate_count_), 0);
  light_alone_.assign(std::size_t(plate_count_), 0);
  intensity_.assign(std::size_t(plate_count_), 0);
  steps_.assign(std::size_t(plate_count_), 0);
  open_pixels_.assign(std::size_t(plate_count_), 0);
}

void ZonePlateLayout::assign_first_come() {
  // Pass 1, ownership: inside its outer ellipse a pixel goes to the first plate (index order)
  // that reaches it; a pixel that a second plate reaches is flagged as contested.
  {
    logging::ProgressReporter progress("overlap map", std::uint64_t(bands_), "bands");
#pragma omp parallel for schedule(dynamic)
    for (int band = 0; band < bands_; ++band) {
      const int row0 = band * kBandRows, row1 = std::min(raster_.height, row0 + kBandRows);
      for (int j = 0; j < plate_count_; ++j) {
        const Plate& plate = plates_[j];
        if (!plate.box.intersects_rows(row0, row1)) continue;
        const double full = plate.optics.full_limit_um();
        for (int iy = std::max(row0, plate.box.y0); iy < std::min(row1, plate.box.y1); ++iy) {
          const double y = raster_.y(iy) - plate.cy;
          for (int ix = plate.box.x0; ix < plate.box.x1; ++ix) {
            if (plate.optics.path_difference_um(raster_.x(ix) - plate.cx, y) >= full) continue;
            const std::uint64_t pixel = std::uint64_t(iy) * raster_.width + ix;
            std::uint16_t& cell = owner_[pixel];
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
}

void ZonePlateLayout::measure_plate_fields() {
  // Pass 2: each plate's field alone and under first-come ownership; contested area.
  {
    logging::ProgressReporter progress("plate fields", std::uint64_t(plate_count_), "plates");
#pragma omp parallel for schedule(dynamic)
    for (int j = 0; j < plate_count_; ++j) {
      Plate& plate = plates_[j];
      std::complex<double> alone = 0, owned = 0;
      std::size_t contested = 0, open_alone = 0, open_owned = 0;
      for (int iy = plate.box.y0; iy < plate.box.y1; ++iy) {
        const double y = raster_.y(iy) - plate.cy;
        for (int ix = plate.box.x0; ix < plate.box.x1; ++ix) {
          const double x = raster_.x(ix) - plate.cx;
          const double delta = plate.optics.path_difference_um(x, y);
          if (delta >= plate.limit) continue;
          const std::uint16_t cell = owner_[std::uint64_t(iy) * raster_.width + ix];
          if (cell & kContestedFlag) ++contested;
          if (!plate.optics.is_open(delta, plate.limit)) continue;
          const auto contribution = plate.optics.focal_contribution(x, y, area_);
          alone += contribution;
          ++open_alone;
          if ((cell & kOwnerMask) == j) {
            owned += contribution;
            ++open_owned;
          }
        }
      }
      intensity_alone_[j] = std::norm(alone);
      light_alone_[j] = focused_light(alone, double(open_alone) * area_, lambda_f_);
      plate.field = owned;
      plate.open_area = double(open_owned) * area_;
      elements_[j].contested_area_um2 = double(contested) * area_;
      progress.advance();
    }
  }
  report_.total_focused_light_alone_mm2 =
      std::accumulate(light_alone_.begin(), light_alone_.end(), 0.0) * 1e-6;
  report_.total_focused_light_first_come_mm2 = total_focused_light(plates_, lambda_f_) * 1e-6;
  for (const auto& element : elements_)
    report_.overlapping_elements += element.contested_area_um2 > 0;
}

void ZonePlateLayout::resolve_overlaps() {
  // Pass 3, greedy resolution: move a contested pixel to another claimant whenever that raises
  // the total focused light sum_j P_j (exact change, not a linearisation). Each move strictly
  // increases the total, so the result is never below the first-come assignment.
  {
    std::size_t contested_pixels = 0;
    for (std::uint16_t cell : owner_) contested_pixels += (cell & kContestedFlag) != 0;
    report_.contested_area_mm2 = double(contested_pixels) * area_ * 1e-6;
  }
  for (int sweep = 0; sweep < config_.overlap_sweeps; ++sweep) {
    std::size_t moves = 0;
    logging::ProgressReporter progress(fmt::format("overlap sweep {}", sweep + 1),
                                       std::uint64_t(plate_count_), "plates");
    // Sequential: each move changes the fields of two plates that later moves depend on.
    for (int k = 0; k < plate_count_; ++k) {
      Plate& to = plates_[k];
      for (int iy = to.box.y0; iy < to.box.y1; ++iy) {
        const double yk = raster_.y(iy) - to.cy;
        for (int ix = to.box.x0; ix < to.box.x1; ++ix) {
          const std::uint64_t pixel = std::uint64_t(iy) * raster_.width + ix;
          const std::uint16_t cell = owner_[pixel];
          const int j = cell & kOwnerMask;
          if (!(cell & kContestedFlag) || j == k) continue;
          const double xk = raster_.x(ix) - to.cx;
          const double delta_k = to.optics.path_difference_um(xk, yk);
          if (delta_k >= to.limit) continue;  // not a claimant
          Plate& from = plates_[j];
          const double xj = raster_.x(ix) - from.cx, yj = raster_.y(iy) - from.cy;
          const bool open_k = to.optics.is_open(delta_k, to.limit);
          const bool open_j =
              from.optics.is_open(from.optics.path_difference_um(xj, yj), from.limit);
          const std::complex<double> gain_k =
              open_k ? to.optics.focal_contribution(xk, yk, area_) : 0.0;
          const std::complex<double> loss_j =
              open_j ? from.optics.focal_contribution(xj, yj, area_) : 0.0;
          const double area_k = open_k ? area_ : 0.0, area_j = open_j ? area_ : 0.0;
          const double before = focused_light(to.field, to.open_area, lambda_f_) +
                                focused_light(from.field, from.open_area, lambda_f_);
          const double after =
              focused_light(to.field + gain_k, to.open_area + area_k, lambda_f_) +
              focused_light(from.field - loss_j, from.open_area - area_j, lambda_f_);
          if (after > before * (1 + 1e-12)) {
            to.field += gain_k;
            to.open_area += area_k;
            from.field -= loss_j;
            from.open_area -= area_j;
            owner_[pixel] = static_cast<std::uint16_t>(k) | kContestedFlag;
            ++moves;
          }
        }
      }
      progress.advance();
    }
    report_.contested_pixels_reassigned += moves;
    if (moves == 0) break;
  }
}

void ZonePlateLayout::bin_owned_fields() {
  // Pass 4: field per path-difference bin over owned pixels, for the equalisation.
#pragma omp parallel for schedule(dynamic)
  for (int j = 0; j < plate_count_; ++j) {
    Plate& plate = plates_[j];
    plate.bins.assign(std::size_t(g_.max_zones) * kBinsPerHalfWave, 0);
    std::complex<double> field = 0;
    for (int iy = plate.box.y0; iy < plate.box.y1; ++iy) {
      const double y = raster_.y(iy) - plate.cy;
      for (int ix = plate.box.x0; ix < plate.box.x1; ++ix) {
        if ((owner_[std::uint64_t(iy) * raster_.width + ix] & kOwnerMask) != j) continue;
        const double x = raster_.x(ix) - plate.cx;
        const double delta = plate.optics.path_difference_um(x, y);
        if (!plate.optics.is_open(delta, plate.limit)) continue;
        const auto contribution = plate.optics.focal_contribution(x, y, area_);
        const auto bin = std::min(plate.bins.size() - 1, std::size_t(delta / bin_width_));
        plate.bins[bin] += contribution;
        field += contribution;
      }
    }
    plate.field = field;
  }
  report_.total_focused_light_resolved_mm2 = total_focused_light(plates_, lambda_f_) * 1e-6;
}

// One equalisation step of plate j (0.1 zone width); false at its cap.
bool ZonePlateLayout::reduce(int j) {
  const int limit = std::min(config_.max_reduction_steps, plates_[j].optics.max_reductions());
  if (steps_[j] >= limit) return false;
  ++steps_[j];
  ++report_.equalisation_steps;
  plates_[j].limit = plates_[j].optics.limit_after_reductions(steps_[j]);
  plates_[j].field = field_at_limit(plates_[j], plates_[j].limit, bin_width_);
  intensity_[j] = std::norm(plates_[j].field);
  return true;
}

void ZonePlateLayout::equalise() {
  // Equalisation (paper section 4.2): reduce bright plates by 0.1 zone width at a time.
  for (int j = 0; j < plate_count_; ++j) intensity_[j] = std::norm(plates_[j].field);
  intensity_resolved_ = intensity_;
  report_.spread_before = spread_of(intensity_);
  if (config_.equalise && plate_count_ > 0 && config_.equalise_rule == EqualiseRule::dimmest) {
    while (true) {
      const auto brightest = std::max_element(intensity_.begin(), intensity_.end());
      const auto dimmest = std::min_element(intensity_.begin(), intensity_.end());
      report_.equalisation_target = config_.equalise_max_over_min * *dimmest;
      if (*brightest <= report_.equalisation_target) {
        report_.equalisation_reached_tolerance = true;
        break;
      }
      // The brightest plate cannot shrink further: the rule stops on its cap.
      if (!reduce(int(brightest - intensity_.begin()))) break;
    }
    report_.plates_at_cap =
        std::size_t(std::count_if(intensity_.begin(), intensity_.end(), [&](double value) {
          return value > report_.equalisation_target;
        }));
  } else if (config_.equalise && plate_count_ > 0) {
    // The target is fixed by the resolved intensities, so the plates are independent.
    report_.equalisation_target = config_.equalise_max_over_percentile *
                                  percentile_of(intensity_resolved_, config_.equalise_percentile);
    for (int j = 0; j < plate_count_; ++j) {
      while (intensity_[j] > report_.equalisation_target)
        if (!reduce(j)) {
          ++report_.plates_at_cap;
          break;
        }
    }
    report_.equalisation_reached_tolerance = report_.plates_at_cap == 0;
  }
  report_.plates_reduced =
      std::size_t(std::count_if(steps_.begin(), steps_.end(), [](int s) { return s > 0; }));
  report_.spread_after = spread_of(intensity_);
}

void ZonePlateLayout::write_raster() {
  // Pass 5, the raster: each pixel follows its owner's zones under the owner's final limit.
#pragma omp parallel for schedule(dynamic)
  for (int band = 0; band < bands_; ++band) {
    const int row0 = band * kBandRows, row1 = std::min(raster_.height, row0 + kBandRows);
    std::vector<std::size_t> local(plate_count_, 0);
    for (int j = 0; j < plate_count_; ++j) {
      const Plate& plate = plates_[j];
      if (!plate.box.intersects_rows(row0, row1)) continue;
      for (int iy = std::max(row0, plate.box.y0); iy < std::min(row1, plate.box.y1); ++iy) {
        const double y = raster_.y(iy) - plate.cy;
        for (int ix = plate.box.x0; ix < plate.box.x1; ++ix) {
          const std::uint64_t pixel = std::uint64_t(iy) * raster_.width + ix;
          if ((owner_[pixel] & kOwnerMask) != j) continue;
          const double delta = plate.optics.path_difference_um(raster_.x(ix) - plate.cx, y);
          if (plate.optics.is_open(delta, plate.limit)) {
            design_.transmission[pixel] = 1;
            ++local[j];
          }
        }
      }
    }
#pragma omp critical
    for (int j = 0; j < plate_count_; ++j) open_pixels_[j] += local[j];
  }
}

// What each element became, and the total focused light.
void ZonePlateLayout::record_elements() {
  for (int j = 0; j < plate_count_; ++j) {
    auto& element = elements_[j];
    const Plate& plate = plates_[j];
    element.reduction_steps = steps_[j];
    element.outer_limit_um = plate.limit;
    element.zones = plate.optics.zone_of(plate.limit * (1 - 1e-12)) + 1;
    const Ellipse outer = plate.optics.level_ellipse(plate.limit);
    element.outer_a_um = outer.a;
    element.outer_b_um = outer.b;
    element.outer_phi_rad = outer.phi;
    element.intensity_alone = intensity_alone_[j];
    element.intensity_resolved = intensity_resolved_[j];
    element.intensity = intensity_[j];
    element.open_area_um2 = double(open_pixels_[j]) * area_;
  }
  double light_final = 0;
  for (int j = 0; j < plate_count_; ++j)
    light_final += focused_light(plates_[j].field, elements_[j].open_area_um2, lambda_f_);
  report_.total_focused_light_final_mm2 = light_final * 1e-6;
}

}  // namespace

void design_zone_plates(const CameraGeometry& geometry, const MaskConfig& config,
                        const RasterGrid& raster, MaskDesign& design) {
  ZonePlateLayout layout(geometry, config, raster, design);
  layout.assign_first_come();
  layout.measure_plate_fields();
  layout.resolve_overlaps();
  layout.bin_owned_fields();
  layout.equalise();
  layout.write_raster();
  layout.record_elements();
}

}  // namespace lwir::optics
