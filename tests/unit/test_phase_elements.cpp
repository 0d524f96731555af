// Phase elements (issue 26): materials, the thin-element transmission, binary phase masks in the
// simulator against a direct quadrature of paper eq. 5, energy conservation, the fourfold focal
// gain of a phase zone plate over an amplitude one, and the diffractive focal shift f ~ 1/lambda.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>

#include "common/analysis/design_study.h"
#include "common/config/config_node.h"
#include "common/core/errors.h"
#include "common/optics/fresnel_lens.h"
#include "common/optics/kirchhoff_simulator.h"
#include "common/optics/mask_artifact.h"
#include "common/optics/mask_design.h"
#include "common/optics/mask_transmission.h"
#include "common/optics/material.h"
#include "common/optics/radiometry.h"
#include "common/recon/sensor_noise.h"
#include "simulator_test_camera.h"

using namespace lwir::optics;
constexpr double kPi = std::numbers::pi;

namespace {

// The small test camera with a square raster of side `raster_side_um`, made a silicon plate
// etched a pi step deep at `lambda_um` by make_phase.
struct PhaseCamera : lwir::test::SmallCamera {
  PhaseCamera(double mask_distance_um, double wavelength_um, double raster_pitch_um,
              double raster_side_um)
      : SmallCamera(mask_distance_um, wavelength_um, raster_pitch_um, 0, raster_side_um) {}
  void make_phase(double lambda_um) {
    raster.model.phase = true;
    raster.model.material = builtin_material("silicon", "test");
    raster.model.substrate_thickness_um = 500;
    raster.model.etch_depth_um = pi_step_etch_depth_um(raster.model.material, lambda_um);
  }
};

// Zones of an on-axis zone plate for focus z at wavelength lambda by the exact path difference;
// zone 0 (the centre) is 1, and the zones alternate out to the raster's corners.
struct OnAxisZones {
  double z, lambda;
  bool operator()(double x, double y) const {
    const double delta = std::sqrt(x * x + y * y + z * z) - z;
    return static_cast<int>(std::floor(delta / (lambda / 2))) % 2 == 0;
  }
};

double centre_intensity(const KirchhoffSimulator& simulator) {
  auto workspace = simulator.make_workspace();
  const auto field = simulator.sensor_field(0, 0, 0, *workspace);
  return std::norm(field.samples[std::size_t(field.rows / 2) * field.columns + field.columns / 2]);
}

}  // namespace

TEST_CASE("materials: built-in indices, tables, and the pi-step etch depth", "[phase]") {
  const auto silicon = builtin_material("silicon", "test");
  const auto germanium = builtin_material("germanium", "test");
  // Silicon is 3.42 and germanium 4.00 across 8-14 um (Handbook of Optics; Icenogle 1976).
  for (double lambda : {8.0, 10.0, 14.0}) {
    CHECK(silicon.refractive_index(lambda) == Approx(3.418).margin(0.004));
    CHECK(germanium.refractive_index(lambda) == Approx(4.004).margin(0.004));
    CHECK(silicon.extinction(lambda) == 0);
  }
  // A pi step in silicon at 10 um: 10 / (2 (n - 1)) = 2.07 um.
  CHECK(pi_step_etch_depth_um(silicon, 10) == Approx(2.068).margin(0.003));
  CHECK_THROWS_AS(builtin_material("unobtainium", "mask.material"), lwir::ConfigError);

  nlohmann::json effective;
  const nlohmann::json section = {{"material", "table"},
                                  {"material_table",
                                   {{"name", "HDPE"},
                                    {"source", "test values"},
                                    {"wavelength_um", {8.0, 12.0}},
                                    {"n", {1.52, 1.56}},
                                    {"kappa", {0.001, 0.003}}}}};
  lwir::config::ConfigNode node(section, "mask", "test.json", effective);
  const auto hdpe = parse_material(node);
  CHECK(hdpe.refractive_index(10) == Approx(1.54));
  CHECK(hdpe.extinction(11) == Approx(0.0025));
  CHECK_THROWS_AS(hdpe.refractive_index(14), lwir::ConfigError);
  // |t| = exp(-2 pi kappa d / lambda), arg t = 2 pi (n - 1) d / lambda.
  const auto t = thin_element_transmission(hdpe, 100, 10);
  CHECK(std::abs(t) == Approx(std::exp(-2 * kPi * 0.002 * 100 / 10)));
  CHECK(std::arg(t) == Approx(std::remainder(2 * kPi * 0.54 * 100 / 10, 2 * kPi)));

  const nlohmann::json unsorted = {{"material", "table"},
                                   {"material_table",
                                    {{"name", "x"},
                                     {"source", "y"},
                                     {"wavelength_um", {12.0, 8.0}},
                                     {"n", {1.5, 1.5}},
                                     {"kappa", {0.0, 0.0}}}}};
  lwir::config::ConfigNode bad(unsorted, "mask", "test.json", effective);
  CHECK_THROWS_AS(parse_material(bad), lwir::ConfigError);
}

TEST_CASE("mask config: transmission phase only for zone plates, its keys only with it",
          "[phase]") {
  nlohmann::json effective;
  const nlohmann::json phase = {
      {"kind", "fzp"}, {"transmission", "phase"}, {"material", "silicon"}};
  lwir::config::ConfigNode node(phase, "mask", "test.json", effective);
  const auto config = parse_mask_config(node);
  CHECK(config.transmission == Transmission::phase);
  CHECK(config.etch_depth_um == 0);  // the pi step at the design wavelength, resolved later
  // What the design and MTF studies call it: the kind and the etch, no comma (a CSV field).
  MaskTransmission model;
  CHECK(MaskSummary{"fzp", 0, 0, 0, 0, 0, 0, model.describe()}.design_label() == "fzp");
  model.phase = true;
  model.material = config.material;
  model.etch_depth_um = 2.068;
  CHECK(MaskSummary{"fzp", 0, 0, 0, 0, 0, 0, model.describe()}.design_label() ==
        "fzp (silicon phase 2.07 um)");
  const nlohmann::json pinhole = {{"kind", "pinhole"}, {"transmission", "phase"}};
  lwir::config::ConfigNode pinhole_node(pinhole, "mask", "test.json", effective);
  CHECK_THROWS_AS(parse_mask_config(pinhole_node), lwir::ConfigError);
  const nlohmann::json stray = {{"kind", "fzp"}, {"etch_depth_um", 2.0}};
  lwir::config::ConfigNode stray_node(stray, "mask", "test.json", effective);
  CHECK_THROWS_AS(parse_mask_config(stray_node), lwir::ConfigError);
}

TEST_CASE("a binary phase mask matches a direct quadrature of eq. 5", "[phase][simulation]") {
  const double lambda = 10, z = 600;
  PhaseCamera camera(z, lambda, 1.0, 400);
  camera.open_where(OnAxisZones{z, lambda});
  camera.make_phase(lambda);
  const KirchhoffSimulator simulator(*camera.geometry, camera.raster, camera.plan,
                                     FieldWeighting::field);
  for (double theta_deg : {0.0, 20.0}) {
    const auto comparison = lwir::test::compare_with_direct(
        camera, simulator, z, lambda, theta_deg, {{0, 0}, {0, 7}, {-11, 3}, {40, -25}}, 3);
    INFO("theta " << theta_deg << ", worst at " << comparison.worst_point << ", peak "
                  << comparison.peak);
    CHECK(comparison.worst < 0.002 * comparison.peak);
  }
}

TEST_CASE("a lossless phase mask conserves energy: flux = cos(theta) times the plate's area",
          "[phase][simulation]") {
  const double lambda = 10, z = 150, side = 600;
  PhaseCamera camera(z, lambda, 0.5, side);
  // The left half etched a pi step deep. Sharp phase steps scatter light to wide angles, some of
  // it past the sensor: about 2 / (pi^2 g0) of width per unit length of a pi step, g0 the spatial
  // frequency that leaves the sensor (sin 57 deg / lambda here), i.e. 0.4 % for this one step
  // (a fine random pattern of 50 um squares loses 4 % that way).
  camera.open_where([](double x, double) { return x < 0; });
  camera.make_phase(lambda);
  const KirchhoffSimulator simulator(*camera.geometry, camera.raster, camera.plan,
                                     FieldWeighting::flux);
  auto workspace = simulator.make_workspace();
  for (double theta_deg : {0.0, 30.0}) {
    const double tangent = std::tan(theta_deg * kPi / 180);
    const auto powers = simulator.cell_powers(tangent, 0, 0, *workspace);
    double flux = 0;
    for (double power : powers) flux += power;
    flux *= camera.geometry->cell_pitch_um() * camera.geometry->cell_pitch_um();
    INFO("theta " << theta_deg);
    CHECK(flux == Approx(std::cos(theta_deg * kPi / 180) * side * side).epsilon(0.012));
    // Not an open plate: the step's dark line runs down the middle of the shadow.
    const int cells = camera.geometry->width_cells();
    const int middle = int(std::lround(cells / 2 + z * tangent / camera.geometry->cell_pitch_um()));
    const double dark = powers[std::size_t(cells / 2) * cells + middle];
    const double bright = powers[std::size_t(cells / 2) * cells + middle + 3];
    CHECK(dark < 0.7 * bright);
  }
}

TEST_CASE("a binary phase zone plate focuses 4x the intensity of the amplitude one",
          "[phase][simulation]") {
  // First-order efficiencies 4/pi^2 (phase) and 1/pi^2 (amplitude): at the focus the etched
  // zones add in phase with the open ones instead of being blocked, doubling the field.
  const double lambda = 10, z = 600;
  PhaseCamera camera(z, lambda, 1.0, 500);  // about 10 zones across the half-width
  camera.open_where(OnAxisZones{z, lambda});
  const KirchhoffSimulator amplitude(*camera.geometry, camera.raster, camera.plan,
                                     FieldWeighting::field);
  const double amplitude_focus = centre_intensity(amplitude);
  camera.make_phase(lambda);
  const KirchhoffSimulator phase(*camera.geometry, camera.raster, camera.plan,
                                 FieldWeighting::field);
  const double phase_focus = centre_intensity(phase);
  INFO("amplitude " << amplitude_focus << ", phase " << phase_focus);
  CHECK(amplitude_focus > 50);  // a real focus: (number of open zones x 2)^2 ~ 100
  CHECK(phase_focus / amplitude_focus == Approx(4).epsilon(0.08));
}

TEST_CASE("a zone plate's focus moves as 1/lambda (f(8 um) = 10/8 f(10 um))",
          "[phase][simulation]") {
  const double design_lambda = 10, design_z = 600, lambda = 8;
  std::vector<double> distances, intensities;
  for (double z = 650; z <= 850; z += 25) {
    PhaseCamera camera(z, lambda, 1.0, 400);
    camera.open_where(OnAxisZones{design_z, design_lambda});
    camera.make_phase(design_lambda);
    const KirchhoffSimulator simulator(*camera.geometry, camera.raster, camera.plan,
                                       FieldWeighting::field);
    distances.push_back(z);
    intensities.push_back(centre_intensity(simulator));
  }
  const auto best =
      std::size_t(std::max_element(intensities.begin(), intensities.end()) - intensities.begin());
  REQUIRE(best > 0);
  REQUIRE(best + 1 < intensities.size());
  // Vertex of the parabola through the best sample and its neighbours.
  const double a = intensities[best - 1], b = intensities[best], c = intensities[best + 1];
  const double z_peak = distances[best] + 0.5 * 25 * (a - c) / (a - 2 * b + c);
  INFO("axial peak at z = " << z_peak << " um");
  CHECK(z_peak == Approx(design_z * design_lambda / lambda).epsilon(0.03));
}

namespace {

// An ideal thin lens of focal length f as a silicon thickness profile over a disc of radius a:
// h(r) = h0 - (sqrt(r^2 + f^2) - f) / (n - 1), the phase that turns a normal plane wave into a
// spherical wave converging on the axis at distance f.
void make_lens(lwir::test::SmallCamera& camera, double f, double a, double lambda, double h0 = 5) {
  auto& raster = camera.raster;
  raster.model.profile = true;
  raster.model.material = builtin_material("silicon", "test");
  const double n = raster.model.material.refractive_index(lambda);
  raster.thickness_um.assign(raster.transmission.size(), 0);
  for (int iy = 0; iy < raster.height_px; ++iy)
    for (int ix = 0; ix < raster.width_px; ++ix) {
      const double r2 = camera.x(ix) * camera.x(ix) + camera.y(iy) * camera.y(iy);
      const std::size_t pixel = std::size_t(iy) * raster.width_px + ix;
      raster.transmission[pixel] = r2 <= a * a;
      raster.thickness_um[pixel] = static_cast<float>(h0 - (std::sqrt(r2 + f * f) - f) / (n - 1));
    }
}

}  // namespace

TEST_CASE("an ideal thin lens focuses the Airy pattern of its aperture", "[phase][simulation]") {
  // f = 1.5 mm, aperture 200 um (NA 0.067), 10 um: first dark ring at 0.61 lambda / NA = 91.5 um.
  const double lambda = 10, f = 1500, a = 100;
  lwir::test::SmallCamera camera(f, lambda, 1.0, 0, 240);
  make_lens(camera, f, a, lambda);
  const KirchhoffSimulator simulator(*camera.geometry, camera.raster, camera.plan,
                                     FieldWeighting::field);
  auto workspace = simulator.make_workspace();
  const auto field = simulator.sensor_field(0, 0, 0, *workspace);
  // The Debye focus of a converging spherical wave of semi-angle alpha, 1/2 (1 + cos) obliquity:
  // I(0) = (k f (1 - cos alpha))^2 ~ (pi a^2 / (lambda f))^2 (paraxially 4.39, here 0.3 % less),
  // I(rho) = I(0) [2 J1(v) / v]^2, v = k rho sin(alpha).
  const double k = 2 * kPi / lambda, sin_alpha = a / std::hypot(a, f);
  const double cos_alpha = f / std::hypot(a, f);
  const double peak = std::pow(k * f * (1 - cos_alpha), 2);
  const int centre_i = field.rows / 2, centre_j = field.columns / 2;
  double worst = 0;
  for (int dj = 0; dj <= 45; ++dj) {  // 0 to 153 um: the core, the first ring and beyond
    const double rho = dj * field.pitch_um;
    const double v = k * rho * sin_alpha;
    const double airy = v == 0 ? peak : peak * std::pow(2 * std::cyl_bessel_j(1.0, v) / v, 2);
    const double measured =
        std::norm(field.samples[std::size_t(centre_i) * field.columns + centre_j + dj]);
    worst = std::max(worst, std::abs(measured - airy));
    INFO("rho " << rho << " um: " << measured << " against Airy " << airy);
    CHECK(std::abs(measured - airy) < 0.01 * peak);
  }
  WARN("ideal lens: worst |I - Airy| = " << worst / peak << " of the peak " << peak);

  // Lossless: the lens puts on the sensor the flux the bare aperture does (the aperture's edge
  // scatters about 3 % of it past the sensor either way, 1 / (2 pi^2 g0) of width per unit of
  // edge with g0 = sin 16 deg / lambda).
  const auto flux_of = [&](const MaskRaster& raster) {
    const KirchhoffSimulator flux_simulator(*camera.geometry, raster, camera.plan,
                                            FieldWeighting::flux);
    auto flux_workspace = flux_simulator.make_workspace();
    double flux = 0;
    for (double power : flux_simulator.cell_powers(0, 0, 0, *flux_workspace)) flux += power;
    return flux * camera.geometry->cell_pitch_um() * camera.geometry->cell_pitch_um();
  };
  auto bare = camera.raster;
  bare.model = MaskTransmission{};
  bare.thickness_um.clear();
  const double lens_flux = flux_of(camera.raster), bare_flux = flux_of(bare);
  double area = 0;
  for (auto inside : camera.raster.transmission) area += inside;
  INFO("lens " << lens_flux << ", bare aperture " << bare_flux << ", area " << area);
  CHECK(lens_flux == Approx(bare_flux).epsilon(0.005));
  CHECK(bare_flux == Approx(area).epsilon(0.05));
}

namespace {

// A silicon lens of f = 1 mm over a 500 um aperture (NA 0.24) at 10 um: sag 13 um at the rim,
// three facets as a kinoform (groove 4.14 um). Its conic k = -1 - (n - 1)^2 makes the thin
// element free of spherical aberration to fourth order ((n - 1) z(r) = sqrt(r^2 + f^2) - f), so
// that its focus can be compared with an ideal lens's.
FresnelLens test_lens(int waves) {
  FresnelLens lens;
  lens.focal_length_um = 1000;
  lens.clear_aperture_um = 500;
  lens.base_thickness_um = 100;
  lens.material = builtin_material("silicon", "test");
  const double n = lens.material.refractive_index(lens.design_wavelength_um);
  lens.conic_constant = -1 - (n - 1) * (n - 1);
  lens.groove_depth_um = waves > 0 ? lens.whole_wave_groove_um(waves) : 0;
  return lens;
}

// The on-axis intensity at distance z and wavelength lambda behind `lens`, or, with ideal_f > 0,
// behind the ideal lens of that focal length over the same aperture (make_lens).
double axial_intensity(const FresnelLens& lens, double z, double lambda, double ideal_f) {
  lwir::test::SmallCamera camera(z, lambda, 1.0, 0, 520);
  if (ideal_f > 0)
    make_lens(camera, ideal_f, 0.5 * lens.clear_aperture_um, lambda);
  else
    fill_fresnel_lens(lens, camera.raster);
  const KirchhoffSimulator simulator(*camera.geometry, camera.raster, camera.plan,
                                     FieldWeighting::field);
  return centre_intensity(simulator);
}

// The axial peak over z = first, first + step, ... last (parabola through the best three).
double axial_peak_um(const FresnelLens& lens, double first, double last, double step, double lambda,
                     double ideal_f = 0) {
  std::vector<double> distances, intensities;
  for (double z = first; z <= last + 1e-9; z += step) {
    distances.push_back(z);
    intensities.push_back(axial_intensity(lens, z, lambda, ideal_f));
  }
  const auto best =
      std::size_t(std::max_element(intensities.begin(), intensities.end()) - intensities.begin());
  if (best == 0 || best + 1 == intensities.size()) return distances[best];
  const double a = intensities[best - 1], b = intensities[best], c = intensities[best + 1];
  return distances[best] + 0.5 * step * (a - c) / (a - 2 * b + c);
}

}  // namespace

TEST_CASE("Fresnel lens profile: the sag of its sphere, cut into grooves", "[phase]") {
  // Spheres here (k = 0), whose sag has the closed form R - sqrt(R^2 - r^2).
  auto whole = test_lens(0), kinoform = test_lens(1);
  whole.conic_constant = kinoform.conic_constant = 0;
  const double R = whole.surface_radius_um();
  CHECK(R == Approx(1000 * 2.41776).epsilon(1e-4));  // lensmaker: R = f (n - 1)
  for (double r : {0.0, 100.0, 250.0})
    CHECK(whole.sag_um(r) == Approx(R - std::sqrt(R * R - r * r)).margin(1e-9));
  CHECK(whole.thickness_um(0) == Approx(100 + whole.sag_um(250)));
  CHECK(whole.thickness_um(250) == Approx(100));
  const double g = kinoform.groove_depth_um;
  CHECK(g == Approx(10 / 2.41776).epsilon(1e-4));  // one wave at 10 um
  CHECK(kinoform.thickness_um(0) == Approx(100 + g));
  // Just inside and outside the first groove's edge, sag(r1) = g: the thickness falls to the base
  // and jumps back by g.
  const double r1 = std::sqrt(2 * R * g - g * g);
  CHECK(kinoform.thickness_um(r1 - 0.01) == Approx(100).margin(0.01));
  CHECK(kinoform.thickness_um(r1 + 0.01) == Approx(100 + g).margin(0.01));
  for (double r = 0; r <= 250; r += 7.3) {
    CHECK(kinoform.thickness_um(r) >= 100);
    CHECK(kinoform.thickness_um(r) <= 100 + g);
  }
  // A paraboloid (k = -1) has sag r^2 / 2R exactly.
  auto parabolic = whole;
  parabolic.conic_constant = -1;
  CHECK(parabolic.sag_um(250) == Approx(250.0 * 250 / (2 * R)).epsilon(1e-12));
}

TEST_CASE(
    "a Fresnel lens focuses like the whole lens at its design wavelength, and its "
    "kinoform's focus moves as 1/lambda",
    "[phase][simulation]") {
  const double lambda_d = 10, f = 1000;
  // Folding by whole waves is invisible at the design wavelength: the same field as the whole lens.
  lwir::test::SmallCamera camera(f, lambda_d, 1.0, 0, 520);
  fill_fresnel_lens(test_lens(0), camera.raster);
  const KirchhoffSimulator whole(*camera.geometry, camera.raster, camera.plan,
                                 FieldWeighting::field);
  auto whole_raster = camera.raster;
  fill_fresnel_lens(test_lens(1), camera.raster);
  const KirchhoffSimulator folded(*camera.geometry, camera.raster, camera.plan,
                                  FieldWeighting::field);
  auto workspace = whole.make_workspace();
  const auto whole_field = whole.sensor_field(0, 0, 0, *workspace);
  const auto folded_field = folded.sensor_field(0, 0, 0, *workspace);
  double peak = 0, worst = 0;
  for (std::size_t i = 0; i < whole_field.samples.size(); ++i) {
    peak = std::max(peak, double(std::norm(whole_field.samples[i])));
    worst = std::max(worst, double(std::abs(std::norm(whole_field.samples[i]) -
                                            std::norm(folded_field.samples[i]))));
  }
  INFO("peak " << peak << ", worst difference " << worst);
  CHECK(peak > 100);  // a focus: about (pi a^2 / lambda f)^2 = 385
  CHECK(worst < 1e-3 * peak);

  // At 8 um the whole (refractive) lens keeps its focal length but for silicon's dispersion,
  // f (n(10) - 1) / (n(8) - 1) = 999.7 um, and the kinoform's moves to f lambda_d / lambda = 1250
  // um. Each is compared with the ideal lens of that focal length over the same aperture, whose
  // axial peak lies a little short of its focus (Fresnel number 6-8: the focal shift of Li and
  // Wolf, about 2-3 %), so the comparison tests the focal length alone.
  const auto silicon = builtin_material("silicon", "test");
  const double f_refractive =
      f * (silicon.refractive_index(lambda_d) - 1) / (silicon.refractive_index(8) - 1);
  const double f_diffractive = f * lambda_d / 8;
  const double refractive = axial_peak_um(test_lens(0), 850, 1100, 25, 8);
  const double refractive_ideal = axial_peak_um(test_lens(0), 850, 1100, 25, 8, f_refractive);
  const double diffractive = axial_peak_um(test_lens(1), 1050, 1350, 25, 8);
  const double diffractive_ideal = axial_peak_um(test_lens(1), 1050, 1350, 25, 8, f_diffractive);
  INFO("axial peaks at 8 um: whole lens " << refractive << " um (ideal " << refractive_ideal
                                          << "), kinoform " << diffractive << " um (ideal "
                                          << diffractive_ideal << ")");
  CHECK(refractive == Approx(refractive_ideal).epsilon(0.01));
  // Away from its design wavelength the kinoform's first order carries spherical aberration
  // (its wavefront is lambda / lambda_d times the design one, whose r^4 term then does not match
  // a lens of f lambda_d / lambda: W040 = (lambda/lambda_d - (lambda/lambda_d)^3) a^4 / 8 f^3 =
  // 0.14 um), which pulls the best focus about 1 % closer, and its zeroth order (19 % of the
  // light) interferes on the axis.
  CHECK(diffractive == Approx(diffractive_ideal).epsilon(0.025));
  CHECK(diffractive > 1.15 * refractive);
}

TEST_CASE("design study: one absolute noise sigma for every design, or the relative rule",
          "[phase]") {
  nlohmann::json effective;
  const nlohmann::json relative = {{"runs", {"a.json"}}};
  lwir::config::ConfigNode relative_node(relative, "design_study", "study.json", effective);
  CHECK(lwir::analysis::parse_design_study_config(relative_node).absolute_sigma == 0);
  const nlohmann::json fixed = {{"runs", {"a.json"}}, {"absolute_sigma", 2.8}};
  lwir::config::ConfigNode fixed_node(fixed, "design_study", "study.json", effective);
  CHECK(lwir::analysis::parse_design_study_config(fixed_node).absolute_sigma == 2.8);
  const nlohmann::json negative = {{"runs", {"a.json"}}, {"absolute_sigma", -1}};
  lwir::config::ConfigNode negative_node(negative, "design_study", "study.json", effective);
  CHECK_THROWS_AS(lwir::analysis::parse_design_study_config(negative_node), lwir::ConfigError);
}

namespace {

// The on-axis cell's power from a uniform scene of unit radiance (um^2 sr: watts per unit band
// radiance) through a silicon thin lens of focal length f over an aperture of radius a, the
// sensor in its focal plane: the cell's row of F summed over the tan grid within `reach`
// directions per axis (the lens is mirror-symmetric in x and y, so one quadrant is computed).
double lens_cell_power(double f, double a, double lambda, int direction_samples, int reach) {
  lwir::test::SmallCamera camera(f, lambda, 1.0, 0, 2 * a + 60, 21, direction_samples);
  make_lens(camera, f, a, lambda, 30);
  const KirchhoffSimulator simulator(*camera.geometry, camera.raster, camera.plan);
  auto workspace = simulator.make_workspace();
  const double c = camera.geometry->cell_pitch_um(), step = c / f;
  std::vector<float> column(21 * 21);
  const std::size_t centre = 10 * 21 + 10;
  double row_sum = 0;
  for (int iy = 0; iy <= reach; ++iy)
    for (int ix = 0; ix <= reach; ++ix) {
      simulator.column(ix * step, iy * step, true, column.data(), *workspace);
      row_sum += (ix == 0 ? 1.0 : 2.0) * (iy == 0 ? 1.0 : 2.0) * column[centre];
    }
  return row_sum * c * c * step * step;
}

}  // namespace

TEST_CASE("an ideal f/2 thin lens camera: uniform-scene cell power and the datasheet NETD",
          "[phase][simulation][radiometry]") {
  // A silicon thin lens, f = 1 mm over a 500 um aperture (f/2, NA 0.24), at 10 um, the sensor in
  // its focal plane. A uniform scene of radiance L puts on a small on-axis cell of area A
  // L A pi sin^2(alpha) = pi A L / (1 + 4 N^2): a thin phase screen conserves radiance (it shifts
  // direction cosines, which keeps d^2u), so this is the etendue of the flat pupil seen from the
  // cell whatever the screen's phase; the paraxial pi A L / (4 N^2) is 6 % more. Each column is
  // its direction cell's mean over 4 x 4 directions (docs/simulation.md, "Direction cells").
  // Measured: 0.9 % below the flat pupil (an open disc of the same raster: 0.9 % below too).
  const double lambda = 10, f = 1000, a = 250, c = 51;
  const double power = lens_cell_power(f, a, lambda, 4, 8);  // 8 cells: the tails to 1 %
  const double number = f / (2 * a);
  const double flat_pupil = kPi * c * c / (1 + 4 * number * number);
  const double paraxial = kPi * c * c / (4 * number * number);
  INFO("cell power " << power << " um^2 sr; flat pupil " << flat_pupil << ", paraxial "
                     << paraxial);
  CHECK(power == Approx(flat_pupil).epsilon(0.02));
  // The datasheet at f/2 and 300 K: NETD 50 mK per 17 um pixel, so 50 / 3 mK per 51 um cell.
  CameraRadiometry radiometry;
  radiometry.cell_pitch_um = c;
  radiometry.mask_distance_um = f;
  lwir::recon::SensorDatasheet sensor;
  sensor.f_number = number;
  const SceneKelvin scene{300, 320};
  const auto noise = lwir::recon::sensor_noise(sensor, scene, radiometry);
  const double netd = lwir::recon::raw_netd_k(noise, power / (c * c * (c / f) * (c / f)));
  CHECK(netd == Approx(0.050 / 3).epsilon(0.03));
}

TEST_CASE("an f/1 thin lens: the direction cell's centre alone aliases, its mean meets the etendue",
          "[phase][simulation][radiometry]") {
  // f = 1 mm over a 1 mm aperture (f/1, NA 0.45). The lens's spot (Airy radius 12 um) is far
  // smaller than a 51 um cell, and its coma moves the spot's centroid 1.13 cells per direction
  // step (ray trace over the aperture: <(1 - u_y^2) / u_z^3>), so the power a cell gets as a
  // function of the direction is a near-box 0.89 steps wide: one sample per step counts it as 1,
  // the paraxial pi A L / (4 N^2), 25 % above the etendue. Measured: centre samples 16.5 % above,
  // 8 x 8 samples per direction cell 0.5 % below (reach 4; 0.2 % below at reach 8).
  const double lambda = 10, f = 1000, a = 500, c = 51;
  const double flat_pupil = kPi * c * c / (1 + 4 * 1.0 * 1.0);
  const double centre = lens_cell_power(f, a, lambda, 1, 4);
  const double mean = lens_cell_power(f, a, lambda, 8, 4);
  INFO("centre samples " << centre / flat_pupil << ", 8 x 8 samples " << mean / flat_pupil
                         << " of the flat pupil");
  CHECK(centre > 1.12 * flat_pupil);
  CHECK(mean == Approx(flat_pupil).epsilon(0.02));
}
