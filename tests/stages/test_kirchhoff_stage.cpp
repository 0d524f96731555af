// lwir-kirchhoff-sim end to end on a tiny camera: F's schema with F* and U* after it, direction
// cells, --output, and what a shifted mask does to F.
#include <catch2/catch.hpp>

#include "kirchhoff_test_run.h"

using namespace lwir;
using namespace lwir::test::kirchhoff;
using Catch::Matchers::Contains;

TEST_CASE("lwir-kirchhoff-sim writes F with its schema", "[kirchhoff]") {
  TinyRun run;
  run.prepare(3, 120);
  const auto result = test::run_command(run.command("kirchhoff-sim"));
  REQUIRE(result.exit_code == 0);
  const auto file = io::Hdf5File::open_read_only((run.artifacts / "F.h5").string());
  CHECK(file.shape("/F") == io::Shape{21, 21});
  CHECK(file.shape("/directions") == io::Shape{21, 3});
  CHECK(file.shape("/wavelengths_um") == io::Shape{3});
  const auto weights = file.read<double>("/weights").data;
  CHECK(weights[0] + weights[1] + weights[2] == Approx(1.0));
  const auto f = file.read<float>("/F").data;
  for (float value : f) REQUIRE((value >= 0 && std::isfinite(value)));
  // Light from the central direction falls mostly on the sensor: the column sum is about the
  // open fraction of the mask times the sensor's cells (within diffraction losses).
  CHECK(file.string_attribute("/", "stage") == "kirchhoff-sim");
  for (const char* name : {"psf_0deg.png", "psf_45deg.png", "psf_corner.png"})
    CHECK(std::filesystem::exists(run.artifacts / name));
  CHECK_FALSE(std::filesystem::exists(run.artifacts / ".F.h5.checkpoint.h5"));

  // The regularised inverse of that F.
  REQUIRE(test::run_command(run.command("tikhonov")).exit_code == 0);
  const auto fstar = io::Hdf5File::open_read_only((run.artifacts / "Fstar.h5").string());
  CHECK(fstar.shape("/Fstar") == io::Shape{21, 21});
  const auto mu = fstar.read<double>("/mu_sweep/mu").data;
  CHECK(fstar.double_attribute("/", "mu") >= mu.front());
  CHECK(fstar.double_attribute("/", "mu") <= mu.back());
  CHECK(fstar.double_attribute("/", "condition_number") > 1);
  CHECK(std::filesystem::exists(run.artifacts / "tikhonov_sweep.png"));

  // And its U* fit.
  const auto fit = test::run_command(run.command("bfgs-fit"));
  REQUIRE(fit.exit_code == 0);
  const auto ustar = io::Hdf5File::open_read_only((run.artifacts / "ustar.h5").string());
  CHECK(ustar.shape("/alpha") == io::Shape{1, 21});  // [terms][cells]
  CHECK(ustar.double_attribute("/", "objective") <=
        ustar.double_attribute("/", "initial_objective"));
  CHECK(ustar.double_attribute("/", "relative_error") < 1.0);
  CHECK(std::filesystem::exists(run.artifacts / "bfgs_convergence.png"));
  CHECK(ustar.string_attribute("/", "fit_objective") ==
        "Frobenius distance to F* + flat-field term");

  // The training-scene fit (ustar.objective "scenes"): a changed ustar slice reruns bfgs-fit
  // alone, and U* does better on the quality scenes than the Frobenius fit.
  const auto mean_ustar_psnr = [](const io::Hdf5File& artifact) {
    // [U^-1, U*, F*][scenes], against each scene's range
    const auto psnr = artifact.read<double>("/quality/psnr_range_db").data;
    const std::size_t scenes = psnr.size() / 3;
    double sum = 0;
    for (std::size_t k = 0; k < scenes; ++k) sum += psnr[scenes + k];
    return sum / double(scenes);
  };
  const double frobenius_psnr = mean_ustar_psnr(ustar);
  auto scene_config = nlohmann::json::parse(tiny_config(3, 120));
  scene_config["ustar"]["objective"] = "scenes";
  scene_config["ustar"]["scene_target"] = "fstar";
  scene_config["ustar"]["training_scenes"] = 64;
  test::write_text(run.config, scene_config.dump(2));
  REQUIRE(test::run_command(run.command("bfgs-fit")).exit_code == 0);
  const auto scene_fit = io::Hdf5File::open_read_only((run.artifacts / "ustar.h5").string());
  CHECK(scene_fit.string_attribute("/", "fit_objective") ==
        "mean |U* y - F* y|^2 over 64 training scenes");
  CHECK(mean_ustar_psnr(scene_fit) > frobenius_psnr);

  // A changed spectrum makes F.h5 stale: tikhonov refuses it and names the stage to rerun.
  test::write_text(run.config, tiny_config(4, 120));
  const auto stale = test::run_command(run.command("tikhonov"));
  CHECK(stale.exit_code == 1);
  CHECK_THAT(stale.output, Contains("F.h5: made from a different config") &&
                               Contains("rerun stage kirchhoff-sim"));
}

TEST_CASE("lwir-kirchhoff-sim: simulation.direction_samples averages each direction cell",
          "[kirchhoff]") {
  // The whole grid (its outermost cells' sub-directions reach beyond the centre samples' range)
  // with 3 x 3 directions per cell: a coded mask's shadow moves smoothly across a cell, so each
  // column keeps its power to a few %, and F moves, but not by much.
  TinyRun run;
  run.prepare(2, 120);
  REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
  const auto centre = run.matrix();
  auto config = nlohmann::json::parse(tiny_config(2, 120));
  config["simulation"]["direction_samples"] = 3;
  test::write_text(run.config, config.dump(2));
  const auto result = test::run_command(run.command("kirchhoff-sim"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  const auto mean = run.matrix();
  REQUIRE(mean.size() == centre.size());
  const std::size_t n = 21;
  double largest_change = 0, largest_power_change = 0;
  for (std::size_t j = 0; j < n; ++j) {
    double power_centre = 0, power_mean = 0;
    for (std::size_t i = 0; i < n; ++i) {
      power_centre += centre[i * n + j];
      power_mean += mean[i * n + j];
      largest_change =
          std::max(largest_change, double(std::abs(mean[i * n + j] - centre[i * n + j])));
    }
    largest_power_change = std::max(largest_power_change, std::abs(power_mean / power_centre - 1));
  }
  const double peak = *std::max_element(centre.begin(), centre.end());
  // Measured: column powers within 2.9 % (the solid angle's curvature and the shadow's edge
  // leaving the sensor, over this camera's wide cells), the largest element moved 16 % of the peak.
  CHECK(largest_power_change < 0.05);
  CHECK(largest_change > 1e-4 * peak);
  CHECK(largest_change < 0.3 * peak);
  const auto file = io::Hdf5File::open_read_only((run.artifacts / "F.h5").string());
  CHECK_THAT(file.string_attribute("/", "config_slice"), Contains("\"direction_samples\":3"));
}

TEST_CASE("lwir-kirchhoff-sim --output never replaces an artifact of the run", "[kirchhoff]") {
  TinyRun run;
  run.prepare(3, 120);
  REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
  const auto hash_of = [](const std::filesystem::path& path) {
    return test::run_command("sha256sum " + path.string()).output.substr(0, 64);
  };
  const auto before_f = hash_of(run.artifacts / "F.h5");
  const auto before_mask = hash_of(run.artifacts / "mask.h5");
  const auto columns_into = [&](const std::filesystem::path& output) {
    return test::run_command(
        run.command("kirchhoff-sim", "--directions 0:2,0:1 --output " + output.string()));
  };
  for (const char* name : {"F.h5", "mask.h5", "ustar.h5"}) {
    const auto refused = columns_into(run.artifacts / name);
    CAPTURE(name, refused.output);
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.output, Contains("artifact of this run") && Contains(name));
  }
  // The same through another spelling of the run directory.
  const auto dotted = columns_into(run.artifacts / "." / "F.h5");
  CHECK(dotted.exit_code == 2);
  CHECK(hash_of(run.artifacts / "F.h5") == before_f);
  CHECK(hash_of(run.artifacts / "mask.h5") == before_mask);
  // Another artifact elsewhere, a non-HDF5 file and a directory are refused too.
  std::filesystem::copy_file(run.artifacts / "ura.h5", run.scratch / "copy.h5");
  auto refused = columns_into(run.scratch / "copy.h5");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("holds a ura/1 artifact"));
  test::write_text(run.scratch / "notes.txt", "keep me");
  CHECK(columns_into(run.scratch / "notes.txt").exit_code == 2);
  CHECK(test::run_command("cat " + (run.scratch / "notes.txt").string()).output == "keep me");
  CHECK(columns_into(run.scratch.path()).exit_code == 2);
  // A place that cannot be written is found before any column is computed.
  refused = columns_into(run.scratch / "notes.txt" / "columns.h5");
  CHECK(refused.exit_code == 1);
  CHECK_THAT(refused.output, Contains("--output") && !Contains("columns from"));
  // Its own earlier columns file may be written again.
  const auto own = run.scratch / "columns.h5";
  REQUIRE(columns_into(own).exit_code == 0);
  CHECK(columns_into(own).exit_code == 0);
  // A bare file name is a file in the current directory.
  const auto relative =
      test::run_command("cd " + run.scratch.path().string() + " && " +
                        run.command("kirchhoff-sim", "--directions 0:2,0:1 --output relative.h5"));
  INFO(relative.output);
  CHECK(relative.exit_code == 0);
  CHECK(std::filesystem::exists(run.scratch / "relative.h5"));
}

TEST_CASE("lwir-kirchhoff-sim: a mask shifted by one cell shifts F by one sensor cell",
          "[kirchhoff]") {
  TinyRun run;
  run.prepare(3, 120);
  REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
  const auto nominal = run.matrix();
  // The mask moved by +51 um (one cell of 3 x 17 um) along x: sensor cell (px, py) now sees
  // what (px - 1, py) saw, for every direction (the simulated mask is periodic, so this is exact
  // up to rounding); the direction grid stays nominal.
  test::write_text(run.config, tiny_config(3, 120, R"(, "mask_offset_x_um": 51)"));
  auto result = test::run_command(run.command("kirchhoff-sim"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  const auto shifted = run.matrix();
  const int w = 7, h = 3;
  const std::size_t n = std::size_t(w) * h;
  float peak = 0;
  for (float value : nominal) peak = std::max(peak, value);
  double worst = 0;
  for (int py = 0; py < h; ++py)
    for (int px = 1; px < w; ++px)
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t p = std::size_t(py) * w + px;
        worst = std::max(worst, double(std::abs(shifted[p * n + j] - nominal[(p - 1) * n + j])));
      }
  CHECK(worst < 1e-4 * peak);
  // And it did move: the unshifted comparison is far off.
  double unmoved = 0;
  for (std::size_t k = 0; k < nominal.size(); ++k)
    unmoved = std::max(unmoved, double(std::abs(shifted[k] - nominal[k])));
  CHECK(unmoved > 0.05 * peak);
  CHECK(io::Hdf5File::open_read_only((run.artifacts / "F.h5").string())
            .double_attribute("/", "mask_offset_x_um") == 51);

  // A changed gap changes F, more for a larger change; no gap at all is refused.
  double previous = 0;
  for (double gap : {20.0, 60.0}) {
    test::write_text(run.config, tiny_config(3, 120, fmt::format(R"(, "gap_change_um": {})", gap)));
    REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
    const auto changed = run.matrix();
    double difference = 0, norm = 0;
    for (std::size_t k = 0; k < nominal.size(); ++k) {
      difference += std::pow(double(changed[k]) - nominal[k], 2);
      norm += double(nominal[k]) * nominal[k];
    }
    const double relative = std::sqrt(difference / norm);
    CAPTURE(gap, relative);
    CHECK(relative > previous);
    CHECK(relative > 0.01);
    previous = relative;
  }
  // A roll of the mask changes F too (and is recorded).
  test::write_text(run.config, tiny_config(3, 120, R"(, "mask_roll_deg": 2)"));
  REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
  const auto rolled = run.matrix();
  double roll_difference = 0, roll_norm = 0;
  for (std::size_t k = 0; k < nominal.size(); ++k) {
    roll_difference += std::pow(double(rolled[k]) - nominal[k], 2);
    roll_norm += double(nominal[k]) * nominal[k];
  }
  CHECK(std::sqrt(roll_difference / roll_norm) > 0.005);
  CHECK(io::Hdf5File::open_read_only((run.artifacts / "F.h5").string())
            .double_attribute("/", "mask_roll_deg") == 2);
  test::write_text(run.config, tiny_config(3, 120, R"(, "gap_change_um": -400)"));
  result = test::run_command(run.command("kirchhoff-sim"));
  CHECK(result.exit_code == 2);
  CHECK_THAT(result.output, Contains("gap_change_um"));
}
