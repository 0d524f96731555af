// Radiometry of F and the sensor's noise (docs/simulation.md, "Radiometric units of F";
// docs/reconstruction.md, "Noise model"), against closed forms and brute-force quadrature.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "common/kaist/grey_kelvin.h"
#include "common/optics/kirchhoff_simulator.h"
#include "common/optics/radiometry.h"
#include "common/recon/decoder_noise.h"
#include "common/recon/measurement.h"
#include "common/recon/sensor_noise.h"
#include "common/recon/temperature_scores.h"
#include "simulator_test_camera.h"

using namespace lwir;
constexpr double kPi = std::numbers::pi;

namespace {

// Planck radiance integrated over wavelengths 0 .. lambda, in closed form: with x = hc /
// (lambda k T) it is the integral of t^3 / (e^t - 1) from x to infinity times 2 k^4 T^4 /
// (h^3 c^2), that is (2 k^4 T^4 / (h^3 c^2)) sum_n e^{-nx} (x^3/n + 3x^2/n^2 + 6x/n^3 + 6/n^4),
// in W / (m^2 sr).
double planck_below(double lambda_um, double temperature_k) {
  constexpr double h = 6.62607015e-34, c = 299792458.0, k = 1.380649e-23;
  const double x = h * c / (lambda_um * 1e-6 * k * temperature_k);
  double sum = 0;
  for (int n = 1; n < 200; ++n)
    sum += std::exp(-n * x) *
           (x * x * x / n + 3 * x * x / (n * n) + 6 * x / (n * n * n) + 6.0 / (n * n * n * n));
  return 2 * std::pow(k * temperature_k, 4) / (h * h * h * c * c) * sum;
}

optics::SpectrumConfig flat_response(double low_um, double high_um) {
  optics::SpectrumConfig spectrum;
  spectrum.wavelength_min_um = low_um;
  spectrum.wavelength_max_um = high_um;
  spectrum.response_wavelengths_um = {low_um, high_um};
  spectrum.response_values = {1, 1};
  return spectrum;
}

}  // namespace

TEST_CASE("band radiance: the Planck integral in closed form, its derivative and inverse",
          "[radiometry]") {
  const auto spectrum = flat_response(8, 14);
  for (double t : {250.0, 293.0, 309.0, 400.0}) {
    const double exact = planck_below(14, t) - planck_below(8, t);
    INFO("T " << t);
    CHECK(optics::band_radiance(spectrum, t) == Approx(exact).epsilon(1e-9));
    const double step = 1e-3;
    const double slope = (planck_below(14, t + step) - planck_below(8, t + step) -
                          planck_below(14, t - step) + planck_below(8, t - step)) /
                         (2 * step);
    CHECK(optics::band_radiance_derivative(spectrum, t) == Approx(slope).epsilon(1e-6));
    CHECK(optics::temperature_of_band_radiance(spectrum, exact) == Approx(t).epsilon(1e-10));
  }
  // 8-14 um at 300 K against the tabulated blackbody fractions F(0 -> lambda T):
  // F(4200 um K) - F(2400 um K) = 0.5160 - 0.1403 of sigma T^4 / pi.
  const double total = 5.670374419e-8 * std::pow(300.0, 4) / kPi;
  CHECK(optics::band_radiance(spectrum, 300) / total == Approx(0.5160 - 0.1403).margin(0.0005));
  // The response weights the integrand: the default cavity absorber (0.95 .. 1) passes a little
  // less.
  optics::SpectrumConfig cavity;
  const double ratio = optics::band_radiance(cavity, 300) / optics::band_radiance(spectrum, 300);
  CHECK(ratio > 0.95);
  CHECK(ratio < 1.0);
  CHECK_THROWS(optics::temperature_of_band_radiance(spectrum, -1));
}

TEST_CASE("scene values in kelvin are linear in band radiance", "[radiometry]") {
  const auto spectrum = flat_response(8, 14);
  const optics::SceneKelvin scene{293, 313};
  CHECK(scene.value_of(spectrum, 293) == Approx(0).margin(1e-12));
  CHECK(scene.value_of(spectrum, 313) == Approx(1).epsilon(1e-12));
  CHECK(scene.temperature_of(spectrum, 0.5) > 293);
  // L(T) is convex: L(303) < (L(293) + L(313)) / 2, so 303 K is below the value 0.5.
  CHECK(scene.value_of(spectrum, 303) < 0.5);
  CHECK(scene.value_of(spectrum, 303) > 0.45);
  for (double v : {-0.3, 0.0, 0.25, 1.0, 2.0})
    CHECK(scene.value_of(spectrum, scene.temperature_of(spectrum, v)) == Approx(v).margin(1e-10));
  // Kelvin per unit at 0: (L(313) - L(293)) / L'(293), above 20 K since L is convex.
  const double per_unit = scene.kelvin_per_unit(spectrum, 0);
  CHECK(per_unit > 20);
  CHECK(per_unit < 23);
  CHECK(scene.kelvin_per_unit(spectrum, 1) < 20);  // the slope at 313 K is steeper
}

TEST_CASE("the sensor noise chain reproduces the datasheet NETD behind its reference lens",
          "[radiometry]") {
  recon::SensorDatasheet sensor;  // 50 mK at f/1, 300 K
  optics::CameraRadiometry camera;
  camera.spectrum = flat_response(8, 14);
  camera.pixel_pitch_um = 17;
  const optics::SceneKelvin scene{300, 320};  // NETD is referred to 300 K
  for (int binning : {1, 3}) {
    for (int frames : {1, 4}) {
      camera.binning = binning;
      camera.cell_pitch_um = 17.0 * binning;
      camera.mask_distance_um = 9400;
      sensor.frames_averaged = frames;
      const auto noise = recon::sensor_noise(sensor, scene, camera);
      // An ideal f/N lens (tau = 1) puts pi L A / (1 + 4 N^2) on each of the cell's pixels: a
      // uniform-scene response (F 1) of that power over the F scale.
      const double n = sensor.f_number, cell_area = std::pow(camera.cell_pitch_um * 1e-6, 2);
      const double lens_response =
          kPi * cell_area / (1 + 4 * n * n) / camera.cell_watts_per_f_radiance();
      const double netd = recon::raw_netd_k(noise, lens_response);
      INFO("binning " << binning << ", frames " << frames);
      // b^2 the signal, b the noise, sqrt(n) the averaging.
      CHECK(netd == Approx(0.050 / binning / std::sqrt(double(frames))).epsilon(1e-9));
      CHECK(noise.output_frame_rate_hz == Approx(30.0 / frames));
      // The ideal lens of the datasheet's f-number at its temperature is the datasheet's (over
      // b and the averaging); at f/2 its cell power falls by (1 + 4) / (1 + 16).
      CHECK(recon::ideal_lens_netd_k(noise, camera, 1.0, 300) ==
            Approx(0.050 / binning / std::sqrt(double(frames))).epsilon(1e-9));
      CHECK(recon::ideal_lens_netd_k(noise, camera, 2.0, 300) ==
            Approx(0.050 * 17 / 5 / binning / std::sqrt(double(frames))).epsilon(1e-9));
    }
  }
}

TEST_CASE("a pinhole camera's cell power from a uniform scene is the geometric etendue",
          "[radiometry][simulation]") {
  // Far from diffraction (Fresnel number a^2 / (lambda z) = 15): the power on the central cell
  // from a uniform scene of radiance L through a hole of radius a is L times the etendue
  // between hole and cell, the integral of z^2 / d^4 over both (parallel planes), computed here
  // by brute force. The simulator gives it through F's radiometric scale: L c^2 (c/z)^2 sum_j
  // F[p][j] over the tan grid of step c/z (the sum of a box-cell response at the cell's own step
  // is its integral). Measured: 0.45 % below at 0 degrees, 0.66 % at 40 degrees.
  const double lambda = 8, z = 1000, a = 350;
  lwir::test::SmallCamera camera(z, lambda, 1.0, 0, 0, 25);
  camera.plan.max_direction_sin_x = std::sin(64 * kPi / 180);  // the window around 40 degrees
  const double c = camera.geometry->cell_pitch_um();
  optics::CameraRadiometry radiometry;
  radiometry.cell_pitch_um = c;
  radiometry.mask_distance_um = z;
  const double scale_um = radiometry.cell_watts_per_f_radiance() / 1e-12;  // in um^2 sr
  const std::size_t centre = 12 * 25 + 12;
  for (double theta_deg : {0.0, 40.0}) {
    const double centre_x = -z * std::tan(theta_deg * kPi / 180);
    camera.open_where(
        [&](double x, double y) { return (x - centre_x) * (x - centre_x) + y * y <= a * a; });
    const optics::KirchhoffSimulator simulator(*camera.geometry, camera.raster, camera.plan);
    auto workspace = simulator.make_workspace();
    // Directions whose light can reach the cell: the hole's shadow (a + c/2) plus the diffracted
    // fringe (a few sqrt(lambda z), stretched along x at an angle); symmetric in y, so y >= 0 is
    // computed and the rest mirrored.
    const double step = c / z, centre_t = -centre_x / z;
    const double cos_theta = std::cos(theta_deg * kPi / 180);
    const int reach = int(std::ceil((a + c / 2 + 3 * std::sqrt(lambda * z)) / c));
    const int reach_x =
        int(std::ceil((a + c / 2 + 4.5 * std::sqrt(lambda * z / cos_theta) / cos_theta) / c));
    std::vector<float> column(25 * 25);
    double row_sum = 0;
    for (int iy = 0; iy <= reach; ++iy)
      for (int ix = -reach_x; ix <= reach_x; ++ix) {
        simulator.column(centre_t + ix * step, iy * step, true, column.data(), *workspace);
        row_sum += (iy == 0 ? 1.0 : 2.0) * column[centre];
      }
    const double simulated = scale_um * row_sum;
    // The etendue by brute force over the rasterised hole (each open raster pixel a point) and
    // the cell (12 x 12 points), in um^2 sr.
    double etendue = 0;
    const int cell_samples = 12;
    const double dc = c / cell_samples, pixel = camera.raster.pitch_um;
    for (int iy = 0; iy < camera.raster.height_px; ++iy)
      for (int ix = 0; ix < camera.raster.width_px; ++ix) {
        if (camera.raster.transmission[std::size_t(iy) * camera.raster.width_px + ix] == 0)
          continue;
        const double hx = camera.x(ix), hy = camera.y(iy);
        for (int k = 0; k < cell_samples; ++k)
          for (int l = 0; l < cell_samples; ++l) {
            const double dx = -c / 2 + (k + 0.5) * dc - hx;
            const double dy = -c / 2 + (l + 0.5) * dc - hy;
            const double d2 = dx * dx + dy * dy + z * z;
            etendue += z * z / (d2 * d2) * pixel * pixel * dc * dc;
          }
      }
    // The small-source form L A_hole A_cell cos^4(theta) / z^2, for the record.
    const double small =
        kPi * a * a * c * c * std::pow(std::cos(theta_deg * kPi / 180), 4) / (z * z);
    INFO("theta " << theta_deg << ": simulated " << simulated << ", etendue " << etendue
                  << ", small-source form " << small << ", directions reach " << reach);
    CHECK(simulated == Approx(etendue).epsilon(0.01));
  }
}

TEST_CASE("the noise of a linear decoder is sigma times the norm of its rows", "[radiometry]") {
  // D n for n ~ N(0, sigma^2 I): std of component i is sigma sqrt(sum_k D_ik^2).
  const std::size_t rows = 6, cols = 40;
  std::mt19937_64 random(5);
  std::normal_distribution<double> normal(0, 1);
  std::vector<double> d(rows * cols);
  for (auto& value : d) value = normal(random);
  const double sigma = 0.3;
  const int draws = 40000;
  std::vector<double> sum_sq(rows, 0);
  for (int t = 0; t < draws; ++t) {
    std::vector<double> noise(cols);
    for (auto& value : noise) value = sigma * normal(random);
    for (std::size_t i = 0; i < rows; ++i) {
      double y = 0;
      for (std::size_t k = 0; k < cols; ++k) y += d[i * cols + k] * noise[k];
      sum_sq[i] += y * y;
    }
  }
  for (std::size_t i = 0; i < rows; ++i) {
    double norm = 0;
    for (std::size_t k = 0; k < cols; ++k) norm += d[i * cols + k] * d[i * cols + k];
    const double predicted = sigma * std::sqrt(norm);
    CHECK(std::sqrt(sum_sq[i] / draws) == Approx(predicted).epsilon(0.02));  // 0.35 % std error
    CHECK(recon::linear_decoder_noise(std::vector<float>(d.begin(), d.end()), cols, i, sigma) ==
          Approx(predicted).epsilon(1e-6));
  }
}

TEST_CASE("noise.model netd: parsed, refused with the other rules' keys, resolved per camera",
          "[radiometry][config]") {
  auto parse = [](const nlohmann::json& value) {
    nlohmann::json effective;
    config::ConfigNode node(value, "noise", "test.json", effective);
    return recon::parse_noise_config(node);
  };
  const auto noise = parse({{"model", "netd"}, {"sensor", {{"netd_mk", 40}}}});
  CHECK(noise.sensor.netd_mk == 40);
  CHECK(noise.sensor.f_number == 1);
  CHECK(noise.scene.zero_k == 293);
  CHECK_THROWS_WITH(noise.sigma_for(1.0), Catch::Contains("internal"));
  CHECK_THROWS_WITH(parse({{"model", "netd"}, {"relative_sigma", 0.01}}),
                    Catch::Contains("noise.relative_sigma"));
  CHECK_THROWS_WITH(parse({{"model", "relative"}, {"sensor", nlohmann::json::object()}}),
                    Catch::Contains("noise.sensor"));
  CHECK_THROWS_WITH(parse({{"model", "netd"}, {"scene", {{"zero_k", 300}, {"one_k", 290}}}}),
                    Catch::Contains("noise.scene.one_k"));
  CHECK_THROWS_WITH(parse({{"model", "netd"}, {"sensor", {{"netd", 50}}}}),
                    Catch::Contains("noise.sensor.netd"));
  // The scene's kelvin mapping under the relative rule: read when given, refused when wrong.
  const auto relative_scene = parse({{"scene", {{"zero_k", 280}, {"one_k", 300}}}});
  CHECK(relative_scene.model == recon::NoiseModel::relative);
  CHECK(relative_scene.scene.zero_k == 280);
  CHECK(parse(nlohmann::json::object()).scene.one_k == 313);
  CHECK_THROWS_WITH(parse({{"scene", {{"zero_k", 300}, {"one_k", 290}}}}),
                    Catch::Contains("noise.scene.one_k"));
  // The same sensor on two cameras: the same watts, different sigma in F's units.
  optics::CameraRadiometry paper, lens;
  lens.binning = 1;
  lens.cell_pitch_um = 17;
  lens.mask_distance_um = 9400;
  const auto on_paper = noise.resolved_for(paper), on_lens = noise.resolved_for(lens);
  CHECK(on_paper.sensor_noise.frame_sigma_w ==
        Approx(3 * on_lens.sensor_noise.frame_sigma_w).epsilon(1e-12));
  CHECK(on_paper.sigma_for(1.0) == on_paper.sigma_for(100.0));  // not relative to the light
  CHECK(on_paper.sigma_for(1.0) > 0);
}

TEST_CASE("a decoder's reconstructed noise: Monte Carlo against sigma times its rows' norms",
          "[radiometry]") {
  // A dense decoder D on a 9 x 7 grid: decoder_noise's pooled deviation over the centre block
  // (and the edge blocks) against sqrt(mean over the block of sigma^2 sum_k D_ik^2).
  const int w = 9, h = 7;
  const std::size_t n = std::size_t(w) * h;
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal(0, 1);
  std::vector<float> d(n * n);
  for (auto& value : d) value = float(normal(random));
  const double sigma = 0.02;
  const auto noise =
      recon::decoder_noise(recon::Reconstructor::dense(d, n, 8), w, h, sigma, 6000, 3);
  auto pooled = [&](std::vector<std::pair<int, int>> cells) {
    double sum = 0;
    for (auto [x, y] : cells) {
      const double s = recon::linear_decoder_noise(d, n, std::size_t(y) * w + x, sigma);
      sum += s * s;
    }
    return std::sqrt(sum / double(cells.size()));
  };
  std::vector<std::pair<int, int>> centre, edge;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      centre.push_back({w / 2 + dx, h / 2 + dy});
      edge.push_back({1 + dx, h / 2 + dy});
      edge.push_back({w - 2 + dx, h / 2 + dy});
    }
  CHECK(noise.draws == 6000);
  CHECK(noise.centre == Approx(pooled(centre)).epsilon(0.01));  // 54,000 samples: 0.3 % std error
  CHECK(noise.edge == Approx(pooled(edge)).epsilon(0.01));
  // The report in kelvin under the netd rule: scene units times kelvin per unit.
  recon::NoiseConfig netd;
  netd.model = recon::NoiseModel::netd;
  const auto resolved = netd.resolved_for(optics::CameraRadiometry{});
  std::vector<float> flat(n, 2.0f);
  const auto report =
      recon::camera_noise_report(resolved, sigma, flat, w, h, optics::SpectrumConfig{});
  CHECK(report.raw_centre == Approx(sigma / 2));
  CHECK(report.kelvin_per_unit == Approx(resolved.sensor_noise.kelvin_per_unit));
  CHECK(report.kelvin_per_unit > 20);
  // The ideal f/1 lens camera on the same 3 x 3-pixel cells: the datasheet's 50 mK over 3.
  CHECK(report.lens_netd_k == Approx(0.050 / 3).epsilon(1e-9));
  CHECK(report.to_json()["noise"]["sensor"]["netd_mk"] == 50.0);
  // The relative rule keeps the scene's kelvin scale (21.9453 K per unit at 293 K on the default
  // spectrum, the Python figure of the next test) but has no lens camera to set beside.
  const auto relative =
      recon::camera_noise_report(recon::NoiseConfig{}, sigma, flat, w, h, optics::SpectrumConfig{});
  CHECK(relative.kelvin_per_unit == Approx(21.9453).epsilon(1e-4));
  CHECK(relative.lens_netd_k == 0);
  CHECK(relative.to_json()["scene_k"]["zero_k"] == 293.0);
  CHECK_FALSE(relative.to_json().contains("lens_netd_k"));
}

TEST_CASE("the paper camera's sensor noise in F's units", "[radiometry]") {
  // Truth from an independent computation (a Python midpoint rule with 200,000 points of the
  // cavity-weighted Planck integral over 8-14 um, the derivative by central differences):
  // L(293 K) 48.4316, L(313 K) 65.3811 W/(m^2 sr), dL/dT(300 K) 0.824758 W/(m^2 sr K);
  // sigma_pixel = 0.05 pi (17 um)^2 dL/dT / 5 = 7.48815e-12 W, sigma_cell 2.24644e-11 W,
  // F scale (51 um)^2 (51 / 3200)^2 = 6.60664e-13 m^2 sr, sigma in F's units 2.00613, one scene
  // unit 21.9453 K at 293 K.
  optics::GeometryConfig geometry;  // the paper camera's defaults: 17 um x 3, 3.2 mm
  const auto camera = optics::camera_radiometry(geometry, optics::SpectrumConfig{});
  const auto noise = recon::sensor_noise(recon::SensorDatasheet{}, optics::SceneKelvin{}, camera);
  CHECK(optics::band_radiance(camera.spectrum, 293) == Approx(48.4316).epsilon(1e-5));
  CHECK(optics::band_radiance(camera.spectrum, 313) == Approx(65.3811).epsilon(1e-5));
  CHECK(noise.pixel_sigma_w == Approx(7.48815e-12).epsilon(1e-5));
  CHECK(noise.cell_sigma_w == Approx(2.24644e-11).epsilon(1e-5));
  CHECK(camera.cell_watts_per_f_radiance() == Approx(6.60664e-13).epsilon(1e-5));
  CHECK(noise.sigma_f == Approx(2.00613).epsilon(1e-4));
  CHECK(noise.kelvin_per_unit == Approx(21.9453).epsilon(1e-4));
}

TEST_CASE("temperature maps: a reconstruction 0.5 K too warm everywhere scores 0.5 K RMS",
          "[radiometry]") {
  // Truth from a Planck integral written out here (midpoint rule, 20,000 steps over 8-14 um, flat
  // response), not from optics/radiometry: scene value v(T) = (L(T) - L(293)) / (L(313) - L(293)).
  const auto radiance = [](double temperature_k) {
    constexpr double h = 6.62607015e-34, c = 299792458, k = 1.380649e-23;
    double sum = 0;
    for (int i = 0; i < 20000; ++i) {
      const double lambda = (8 + 6 * (i + 0.5) / 20000) * 1e-6;
      sum += 2 * h * c * c / std::pow(lambda, 5) / std::expm1(h * c / (lambda * k * temperature_k));
    }
    return sum;
  };
  const auto value = [&](double temperature_k) {
    return (radiance(temperature_k) - radiance(293)) / (radiance(313) - radiance(293));
  };
  optics::SpectrumConfig flat;
  flat.response_wavelengths_um = {8, 14};
  flat.response_values = {1, 1};
  const recon::TemperatureMap map(optics::SceneKelvin{}, flat);
  CHECK(map.kelvin(0) == Approx(293).margin(1e-5));  // linear between nodes: uK
  CHECK(map.kelvin(1) == Approx(313).margin(1e-5));
  CHECK(map.kelvin(value(300)) == Approx(300).margin(1e-4));
  CHECK(map.kelvin(value(330)) == Approx(330).margin(1e-4));
  // A 16-pixel map from 293 to 308 K, reconstructed 0.5 K warm.
  std::vector<double> truth, warm;
  for (int p = 0; p < 16; ++p) {
    truth.push_back(value(293 + p));
    warm.push_back(value(293.5 + p));
  }
  const auto score = recon::score_temperature(truth, warm, map);
  CHECK(score.rmse_k == Approx(0.5).epsilon(1e-3));
  CHECK(score.range_k == Approx(15).epsilon(1e-5));
  CHECK(score.psnr_range_db == Approx(20 * std::log10(15 / 0.5)).epsilon(1e-3));
  // Values beyond the table are clamped (a reconstruction far below the scene's range).
  CHECK(map.kelvin(-50) == map.kelvin(-2));
  CHECK(recon::score_temperature(truth, truth, map).psnr_range_db == 0);  // perfect: no PSNR
}

TEST_CASE("temperature scale: the record beside a truth stack maps as its scene and spectrum",
          "[radiometry]") {
  // A 280-320 K scene on a flat 8-14 um response, through the JSON record sensor.h5 keeps.
  recon::TemperatureScale scale;
  scale.scene = {280, 320};
  scale.spectrum =
      nlohmann::json::parse(R"({"response_wavelengths_um": [8, 14], "response_values": [1, 1]})");
  const auto map = recon::TemperatureScale::from_json(scale.to_json(), "sensor.h5").map();
  CHECK(map.kelvin(0) == Approx(280).margin(1e-5));
  CHECK(map.kelvin(1) == Approx(320).margin(1e-5));
  optics::SpectrumConfig flat;
  flat.response_wavelengths_um = {8, 14};
  flat.response_values = {1, 1};
  const recon::TemperatureMap direct(optics::SceneKelvin{280, 320}, flat);
  for (double v : {-0.5, 0.25, 0.5, 1.7}) CHECK(map.kelvin(v) == Approx(direct.kelvin(v)));
  // A damaged record is refused naming the file.
  const auto refused = [](const std::string& text, const std::string& why) {
    CHECK_THROWS_WITH(recon::TemperatureScale::from_json(text, "run/sensor.h5"),
                      Catch::Matchers::Contains("run/sensor.h5") && Catch::Matchers::Contains(why));
  };
  refused("not json", "not a temperature scale");
  refused(R"({"zero_k": 293, "spectrum": {}})", "not a temperature scale");
  refused(R"({"zero_k": 313, "one_k": 293, "spectrum": {}})", "maps 0 to 313 K");
  refused(R"({"zero_k": 293, "one_k": 313, "spectrum": {"nodes": "x"}})", "does not validate");
  refused(R"({"zero_k": 293, "one_k": 313, "spectrum": {"colour": 1}})", "does not validate");
}

TEST_CASE("KAIST grey as temperature: the tabulated mapping and its way back", "[radiometry]") {
  const auto spectrum = flat_response(8, 14);
  const optics::SceneKelvin scene{293, 313};
  const kaist::GreyKelvin grey(283, 323, scene, spectrum);
  // Grey g is T = 283 + 40 g; its scene value is the band integral's (the table is exact at the
  // nodes and within 1e-6 between).
  for (double g : {0.0, 0.1, 0.25, 0.5, 0.777, 1.0}) {
    INFO("grey " << g);
    CHECK(grey.temperature_of_grey(g) == Approx(283 + 40 * g));
    CHECK(grey.scene_of_grey(g) == Approx(scene.value_of(spectrum, 283 + 40 * g)).margin(1e-6));
    CHECK(grey.grey_of_scene(grey.scene_of_grey(g)) == Approx(g).margin(1e-5));
  }
  // 293 K and 313 K are the scene's 0 and 1: greys 0.25 and 0.75.
  CHECK(grey.scene_of_grey(0.25) == Approx(0.0).margin(1e-6));
  CHECK(grey.scene_of_grey(0.75) == Approx(1.0).margin(1e-6));
}
