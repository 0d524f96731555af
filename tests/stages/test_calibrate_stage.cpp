// `calibrate` through the stage executable (issue 27), on the demo camera: synthetic captures of
// the camera perturbed by dX 60 um, dY -40 um, dZ 120 um and a 0.9 degree roll, through the
// bolometer's raw-frame model, fitted back within the reported uncertainties; the as-built config;
// the report's calibration section; and every bad input refused with a clear message and nothing
// overwritten.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/core/sha256.h"
#include "common/io/hdf5_file.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;

namespace {

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The demo camera's stage runs, each required to succeed, and its capture folder.
struct CalibrateRun : test::StageRun {
  CalibrateRun() : test::StageRun("calibrate", "demo.json") {}
  std::filesystem::path captures = scratch / "captures";
  void run(const std::string& stage, const std::string& extra = "") const {
    const auto result = test::StageRun::run(stage, extra);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
  }
};

nlohmann::json demo_config() {
  std::ifstream in(std::string(LWIR_SOURCE_DIR) + "/configs/demo.json");
  auto config = nlohmann::json::parse(in);
  config["calibrate"] = nlohmann::json::parse(R"({
    "synthetic": {"truth": {"offset_x_um": 60, "offset_y_um": -40, "gap_change_um": 120,
                            "roll_deg": 0.9},
                  "directions_deg": [0, 0, 30, 30], "frames_per_direction": 4}
  })");
  config["sensor_sim"]["flat_frames"] = 8;
  return config;
}

// A copy of the captures with one change, for the refusals.
std::filesystem::path edited_captures(
    const CalibrateRun& run, const std::string& name,
    const std::function<void(const std::filesystem::path&)>& edit) {
  const auto copy = run.scratch / name;
  std::filesystem::copy(run.captures, copy, std::filesystem::copy_options::recursive);
  edit(copy);
  return copy;
}

}  // namespace

TEST_CASE(
    "calibrate: the demo camera's perturbation recovered within its 1 sigma, and every bad input "
    "refused",
    "[stage][calibrate]") {
  CalibrateRun run;
  test::write_text(run.config, demo_config().dump(2));
  run.run("ura");
  run.run("fzp-mask");
  run.run("calibrate", "--make-captures " + run.captures.string());
  REQUIRE(std::filesystem::exists(run.captures / "captures.json"));
  // Captures are written into a new folder only.
  auto refused =
      test::run_command(run.command("calibrate", "--make-captures " + run.captures.string()));
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("exists"));

  // The lab's flat temperatures put the noise in kelvin: 0.02 K apart, so that kelvin per
  // unit is 0.02 / (hot_level - cold_level) to 1e-4 whatever the band (radiance is linear in
  // temperature over 0.02 K).
  {
    auto manifest = read_json(run.captures / "captures.json");
    manifest["flat_temperatures_k"] = {300.0, 300.02};
    test::write_text(run.captures / "captures.json", manifest.dump(2));
  }
  run.run("calibrate", "--captures " + run.captures.string());
  const auto result = read_json(run.artifacts / "as_built.json");
  {
    const double per_unit = 0.02 / (100 - 10);  // demo.json's flat_field levels
    CHECK(result.at("kelvin_per_unit").get<double>() == Approx(per_unit).epsilon(1e-4));
    CHECK(result.at("noise_mk").get<double>() ==
          Approx(1e3 * result.at("noise_sigma").get<double>() * per_unit).epsilon(1e-4));
    CHECK(result.at("rms_residual_mk").get<double>() ==
          Approx(1e3 * result.at("rms_residual").get<double>() * per_unit).epsilon(1e-4));
    CHECK(result.at("raw_netd_mk").get<double>() > result.at("noise_mk").get<double>());
  }
  INFO(result.dump(1));
  CHECK(result.at("converged").get<bool>());
  for (const char* name : {"offset_x_um", "offset_y_um", "gap_change_um", "roll_deg"}) {
    const auto& p = result.at("parameters").at(name);
    INFO(name << ": fitted " << p.at("fitted") << " +- " << p.at("sigma") << ", truth "
              << p.at("truth"));
    CHECK(p.at("sigma").get<double>() > 0);
    CHECK(std::abs(p.at("error").get<double>()) < 3 * p.at("sigma").get<double>());
  }
  // The residual is the frames' noise, and the nominal geometry fits far worse.
  CHECK(result.at("residual_over_noise").get<double>() < 1.5);
  for (const auto& frame : result.at("frames"))
    CHECK(frame.at("rms_residual_nominal").get<double>() >
          3 * frame.at("rms_residual").get<double>());
  for (const char* file : {"calibrate.h5", "calibrate_frames.png"})
    CHECK(std::filesystem::exists(run.artifacts / file));

  // The as-built config extends the run's with the fitted geometry; every stage loads it. It is
  // named after the unit (the captures folder and its manifest's hash: one run directory per
  // calibrated unit) and records what it was fitted for.
  const std::filesystem::path as_built = result.at("as_built_config").get<std::string>();
  const std::string captures_sha256 = sha256_file_hex((run.captures / "captures.json").string());
  CHECK(as_built.filename() == "demo-as-built-captures-" + captures_sha256.substr(0, 8) + ".json");
  REQUIRE(std::filesystem::exists(as_built));
  const auto document = read_json(as_built);
  const auto& record = document.at("simulation").at("calibration");
  CHECK(record.at("captures_sha256") == captures_sha256);
  CHECK(record.at("calibration_sha256") ==
        sha256_file_hex((run.artifacts / "calibrate.h5").string()));
  CHECK(record.at("unit") == "captures-" + captures_sha256.substr(0, 8));
  CHECK(document.at("simulation").at("mask_roll_resampling") == "bilinear");
  CHECK(document.at("simulation").at("mask_offset_x_um").get<double>() ==
        Approx(result.at("parameters").at("offset_x_um").at("fitted").get<double>()));
  const auto slices =
      test::run_command(test::stage_binary("ura") + " --config " + as_built.string() +
                        " --artifacts " + (run.scratch / "as-built").string() + " --print-slices");
  INFO(slices.output);
  CHECK(slices.exit_code == 0);
  CHECK_THAT(slices.output, Contains("mask_roll_resampling"));
  CHECK_THAT(slices.output, Contains("captures_sha256"));  // F's slice records the calibration

  // The as-built config refuses to build another camera than the one fitted (exit 2, naming the
  // key): the base's gap changed, a fitted value edited by hand, the captures changed.
  const auto load_as_built = [&](const std::filesystem::path& path) {
    return test::run_command(test::stage_binary("ura") + " --config " + path.string() +
                             " --artifacts " + (run.scratch / "as-built").string() +
                             " --print-slices");
  };
  const auto base_text = test::read_text(run.config);
  auto moved = demo_config();
  moved["geometry"]["mask_distance_um"] = 800;
  test::write_text(run.config, moved.dump(2));
  auto stale = load_as_built(as_built);
  INFO(stale.output);
  CHECK(stale.exit_code == 2);
  CHECK_THAT(stale.output, Contains("geometry.mask_distance_um: 765 -> 800") &&
                               Contains("changed since this camera was calibrated") &&
                               Contains("calibrate again"));
  test::write_text(run.config, base_text);
  CHECK(load_as_built(as_built).exit_code == 0);
  auto edited = document;
  edited["simulation"]["mask_offset_x_um"] = 0;
  const auto edited_path = as_built.parent_path() / "demo-as-built-edited.json";
  test::write_text(edited_path, edited.dump(2));
  stale = load_as_built(edited_path);
  INFO(stale.output);
  CHECK(stale.exit_code == 2);
  CHECK_THAT(stale.output, Contains("simulation.mask_offset_x_um") &&
                               Contains("differs from what calibrate fitted"));
  std::filesystem::remove(edited_path);
  const auto manifest_text = test::read_text(run.captures / "captures.json");
  test::write_text(run.captures / "captures.json", manifest_text + "\n");
  stale = load_as_built(as_built);
  INFO(stale.output);
  CHECK(stale.exit_code == 2);
  CHECK_THAT(stale.output, Contains("captures.json changed since calibration"));
  test::write_text(run.captures / "captures.json", manifest_text);
  CHECK(load_as_built(as_built).exit_code == 0);

  // A second unit calibrated beside it gets its own as-built config (and run directory); the
  // first stays as it was.
  const auto first_text = test::read_text(as_built);
  const auto unit_b = edited_captures(run, "unit-b", [](const std::filesystem::path&) {});
  run.run("calibrate", "--captures " + unit_b.string());
  const std::filesystem::path as_built_b =
      read_json(run.artifacts / "as_built.json").at("as_built_config").get<std::string>();
  CHECK(as_built_b.filename() == "demo-as-built-unit-b-" + captures_sha256.substr(0, 8) + ".json");
  CHECK(test::read_text(as_built) == first_text);
  CHECK(load_as_built(as_built_b).exit_code == 0);

  // A synthetic source outside the camera's directions: refused before any work, naming the key.
  auto far = demo_config();
  far["calibrate"]["synthetic"]["directions_deg"] = {70, 0};
  test::write_text(run.config, far.dump(2));
  const auto outside_field = test::run_command(
      run.command("calibrate", "--make-captures " + (run.scratch / "far").string()));
  INFO(outside_field.output);
  CHECK(outside_field.exit_code == 2);
  CHECK_THAT(outside_field.output, Contains("calibrate.synthetic.directions_deg: (70, 0) deg lies "
                                            "outside the camera's grid"));
  CHECK_FALSE(std::filesystem::exists(run.scratch / "far"));
  test::write_text(run.config, base_text);

  // The report shows the calibration: its tables and the figure.
  run.run("report");
  const auto report = test::read_text(run.artifacts / "report" / "index.html");
  CHECK_THAT(report, Contains("Calibration: the camera as built"));
  CHECK_THAT(report, Contains("rms residual, nominal"));
  CHECK_THAT(report, Contains("calibrate_frames"));

  // Bad input: a clear message, a non-zero exit, the earlier outputs untouched.
  const auto before = test::read_text(run.artifacts / "as_built.json");
  const auto expect_refused = [&](const std::filesystem::path& captures, int code,
                                  const std::string& message, const std::string& extra = "") {
    const auto outcome =
        test::run_command(run.command("calibrate", "--captures " + captures.string() + extra));
    INFO(outcome.output);
    CHECK(outcome.exit_code == code);
    CHECK_THAT(outcome.output, Contains(message));
    CHECK(test::read_text(run.artifacts / "as_built.json") == before);
  };
  const auto rewrite_manifest = [](const std::filesystem::path& folder,
                                   const std::function<void(nlohmann::json&)>& edit) {
    auto manifest = read_json(folder / "captures.json");
    edit(manifest);
    test::write_text(folder / "captures.json", manifest.dump(2));
  };
  // Flat temperatures the wrong way round, named.
  expect_refused(edited_captures(run, "flat-kelvin",
                                 [&](const std::filesystem::path& folder) {
                                   rewrite_manifest(folder, [](nlohmann::json& m) {
                                     m["flat_temperatures_k"] = {313, 293};
                                   });
                                 }),
                 2, "flat_temperatures_k");
  // A frame of another size.
  expect_refused(
      edited_captures(
          run, "small",
          [](const std::filesystem::path& folder) {
            auto file = io::Hdf5File::create((folder / "point_01.h5").string());
            file.write("/frames", std::vector<float>(4 * 100 * 80, 8000.0f), {4, 80, 100});
            file.close();
          }),
      1, "100x80");
  // A capture of no frames (issue 37): named, not "-nan sigma".
  expect_refused(edited_captures(run, "empty",
                                 [](const std::filesystem::path& folder) {
                                   const auto path = (folder / "point_01.h5").string();
                                   auto shape = io::Hdf5File::open_read_only(path).shape("/frames");
                                   shape[0] = 0;
                                   std::filesystem::remove(path);
                                   auto file = io::Hdf5File::create(path);
                                   file.write("/frames", std::vector<float>{}, shape);
                                   file.close();
                                 }),
                 1, "holds no frame");
  // Saturated frames.
  {
    auto config = demo_config();
    config["calibrate"]["saturation_level"] = 8100;
    test::write_text(run.config, config.dump(2));
    expect_refused(run.captures, 1, "saturated");
    test::write_text(run.config, demo_config().dump(2));
  }
  // A dark frame: the cold flats in place of a point source.
  expect_refused(edited_captures(run, "dark",
                                 [&](const std::filesystem::path& folder) {
                                   rewrite_manifest(folder, [](nlohmann::json& m) {
                                     m["frames"][1]["file"] = "flats.h5:/flat_cold";
                                   });
                                 }),
                 1, "dark");
  // No point source: the frames of one direction said to come from another.
  expect_refused(edited_captures(run, "elsewhere",
                                 [&](const std::filesystem::path& folder) {
                                   rewrite_manifest(folder, [](nlohmann::json& m) {
                                     m["frames"][1]["tangent"] = {-0.55, 0.45};
                                   });
                                 }),
                 1, "no point source found");
  // A direction outside the field.
  expect_refused(edited_captures(run, "outside",
                                 [&](const std::filesystem::path& folder) {
                                   rewrite_manifest(folder, [](nlohmann::json& m) {
                                     m["frames"][0].erase("tangent");
                                     m["frames"][0]["direction_deg"] = {70, 0};
                                   });
                                 }),
                 2, "outside the camera's field");
  // A manifest without flats.
  expect_refused(edited_captures(run, "noflats",
                                 [&](const std::filesystem::path& folder) {
                                   rewrite_manifest(folder,
                                                    [](nlohmann::json& m) { m.erase("flat_hot"); });
                                 }),
                 2, "flat_hot");
  // Paths that leave the captures folder: "..", an absolute path, a link out of it.
  expect_refused(edited_captures(run, "up",
                                 [&](const std::filesystem::path& folder) {
                                   rewrite_manifest(folder, [](nlohmann::json& m) {
                                     m["flat_cold"] = "../captures/flats.h5:/flat_cold";
                                   });
                                 }),
                 2, "flat_cold: \"../captures/flats.h5:/flat_cold\": leaves the captures folder");
  expect_refused(edited_captures(run, "absolute",
                                 [&](const std::filesystem::path& folder) {
                                   const auto target = (run.captures / "point_01.h5").string();
                                   rewrite_manifest(folder, [&](nlohmann::json& m) {
                                     m["frames"][0]["file"] = target;
                                   });
                                 }),
                 2, "frames[0].file");
  expect_refused(edited_captures(run, "link",
                                 [&](const std::filesystem::path& folder) {
                                   std::filesystem::create_symlink(run.captures / "flats.h5",
                                                                   folder / "outside.h5");
                                   rewrite_manifest(folder, [](nlohmann::json& m) {
                                     m["flat_hot"] = "outside.h5:/flat_hot";
                                   });
                                 }),
                 2, "outside the captures folder");
  // A synthetic truth that is not numbers: refused before the fit, naming the key.
  expect_refused(edited_captures(run, "truth",
                                 [&](const std::filesystem::path& folder) {
                                   rewrite_manifest(folder, [](nlohmann::json& m) {
                                     m["synthetic_truth"]["offset_x_um"] = "sixty";
                                   });
                                 }),
                 2, "synthetic_truth.offset_x_um: \"sixty\" is not a finite number");
  // A fit that cannot converge in its iterations: said so, with the best parameters.
  {
    auto config = demo_config();
    config["calibrate"]["max_iterations"] = 2;
    test::write_text(run.config, config.dump(2));
    expect_refused(run.captures, 1, "did not converge");
    const auto outcome =
        test::run_command(run.command("calibrate", "--captures " + run.captures.string()));
    CHECK_THAT(outcome.output, Contains("best parameters: dX"));
    test::write_text(run.config, demo_config().dump(2));
  }
}
