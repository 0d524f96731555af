// lwir-design-study end to end on a small camera: focal spots where the mask's elements put
// them, the MTF from patch columns, column-cache reuse, the claims.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/io/hdf5_file.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;

TEST_CASE("lwir-design-study: focal spots, MTF from patch columns, cache and claims", "[design]") {
  test::ScratchDirectory scratch("design");
  const auto artifacts = scratch / "artifacts";
  // A 21 x 13 camera (Singer q = 16) with one spectral node: big enough for an 8-row patch.
  auto camera = test::tiny_camera_config();
  camera["ura"] = nlohmann::json::parse(R"({"q": 16, "width": 21, "height": 13})");
  camera["geometry"]["mask_distance_um"] = 700;
  camera["spectrum"]["nodes"] = 1;
  test::write_text(scratch / "fzp.json", camera.dump(2));
  camera["mask"]["kind"] = "fzp-untuned";
  test::write_text(scratch / "untuned.json", camera.dump(2));
  for (const char* run : {"fzp", "untuned"})
    for (const char* stage : {"ura", "fzp-mask"})
      REQUIRE(test::run_command(test::stage_binary(stage) + " --config " +
                                (scratch / (std::string(run) + ".json")).string() +
                                " --artifacts " + (artifacts / run).string())
                  .exit_code == 0);
  const auto study = nlohmann::json::parse(fmt::format(
      R"({{"design_study": {{"runs": ["{}", "{}"], "artifacts_root": "{}",
           "angles_deg": [0, 10, 20], "mtf_angles_deg": [0, 10], "full_scale_stride": 3}},
          "mtf": {{"angles_deg": [0], "patch_rows": 8, "patch_half_width": 4,
                   "min_side_cells": 3, "target_width_cells": 8, "repeats": 3}}}})",
      (scratch / "fzp.json").string(), (scratch / "untuned.json").string(), artifacts.string()));
  test::write_text(scratch / "study.json", study.dump(2));
  const std::string command = test::stage_binary("design-study") + " --config " +
                              (scratch / "study.json").string() + " --artifacts " +
                              (artifacts / "study").string();
  const auto result = test::run_command(command);
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  std::ifstream in(artifacts / "study" / "design_study.json");
  const auto table = nlohmann::json::parse(in);
  REQUIRE(table["designs"].size() == 2);
  const auto& fzp = table["designs"][0];
  CHECK(fzp["design"] == "fzp");
  CHECK(fzp["columns_reused"] == 0);
  // The zone plates focus: the cells where the elements put their spots hold several times the
  // diffuse background, and a good share of the column's power (0.19 at least on these 3-zone
  // plates, whose closed zone and outer open zone also send light to the background).
  for (const auto& row : fzp["optics"]) {
    if (!row["inside"].get<bool>()) continue;
    CAPTURE(row.dump());
    CHECK(row["spots"].get<int>() > 0);
    CHECK(row["spot_power"].get<double>() > 3 * row["background"].get<double>());
    CHECK(row["spot_fraction"].get<double>() > 0.15);
  }
  // The 0-degree edge is measured on its 9 x 8 patch with a sharp optics-limited MTF.
  const auto& centre = fzp["mtf"][0];
  CHECK(centre["status"] == "measured");
  // In kelvin: the patch decoder's NETD and the raw frame's, on the scene's mapping.
  CHECK(fzp["kelvin_per_unit"].get<double>() > 1);
  CHECK(fzp["raw_netd_k_centre"].get<double>() ==
        Approx(fzp["raw_noise_centre"].get<double>() * fzp["kelvin_per_unit"].get<double>()));
  CHECK(centre["netd_k"].get<double>() > 0);
  CHECK(centre["patch"] == nlohmann::json::array({9, 8}));
  CHECK(centre["mtf50_cycles_per_cell"].get<double>() > 0.15);
  CHECK(centre["mtf50_cycles_per_cell"].get<double>() <= 1.0);
  REQUIRE(table["claims"].size() == 4);
  CHECK(table["claims"][1]["verdict"] == "not evaluated");  // no MURA run
  CHECK(table["claims"][2]["verdict"] == "not evaluated");  // no Fresnel-lens run
  for (const char* file :
       {"design_spot_power.png", "design_background.png", "design_modulation.png",
        "design_spot_fraction.png", "design_mtf.png", "design_study.csv", "design_study.h5"})
    CHECK(std::filesystem::exists(artifacts / "study" / file));

  // Shards fill the column caches for a scoring run that simulates nothing, and the check names
  // the shards whose columns are missing (here: all, in a fresh set of runs).
  for (const char* run : {"fzp", "untuned"})
    std::filesystem::remove_all(artifacts / run / "column_cache");
  const auto before = test::run_command(command + " --check-shards 2");
  REQUIRE(before.exit_code == 0);
  CHECK_THAT(before.output, Contains("shard 0/2: ") && Contains("shard 1/2: ") &&
                                Contains("columns not in the caches"));
  for (int index = 0; index < 2; ++index) {
    const auto part = test::run_command(command + fmt::format(" --shard {}/2", index));
    INFO(part.output);
    REQUIRE(part.exit_code == 0);
    CHECK_THAT(part.output,
               Contains(fmt::format("shard {}/2: ", index)) && Contains("from the column caches"));
  }
  const auto after = test::run_command(command + " --check-shards 2");
  REQUIRE(after.exit_code == 0);
  CHECK_THAT(after.output, !Contains("columns not in the caches"));
  CHECK(test::run_command(command + " --check-shards 0").exit_code == 2);

  // A rerun computes no column and gives the same numbers.
  const auto again = test::run_command(command);
  REQUIRE(again.exit_code == 0);
  std::ifstream in_again(artifacts / "study" / "design_study.json");
  auto table_again = nlohmann::json::parse(in_again);
  CHECK(table_again["designs"][0]["columns_simulated"] == 0);
  CHECK(table_again["designs"][0]["columns_from"] == "column cache");
  const auto without_counts = [](nlohmann::json document) {
    for (auto& design : document["designs"])
      for (const char* key : {"seconds", "columns_simulated", "columns_reused", "columns_from"})
        design.erase(key);
    return document;
  };
  CHECK(without_counts(table_again) == without_counts(table));

  // With the run's whole F up to date, its columns are read from F.h5 (none simulated, the cache
  // not needed) and give the same numbers, bit for bit; an F.h5 of another camera is passed over.
  for (const char* run : {"fzp", "untuned"}) {
    const auto whole = test::run_command(test::stage_binary("kirchhoff-sim") + " --config " +
                                         (scratch / (std::string(run) + ".json")).string() +
                                         " --artifacts " + (artifacts / run).string());
    INFO(whole.output);
    REQUIRE(whole.exit_code == 0);
    std::filesystem::remove_all(artifacts / run / "column_cache");
  }
  std::filesystem::copy_file(artifacts / "fzp" / "F.h5", artifacts / "untuned" / "F.h5",
                             std::filesystem::copy_options::overwrite_existing);
  const auto from_whole = test::run_command(command);
  INFO(from_whole.output);
  REQUIRE(from_whole.exit_code == 0);
  CHECK_THAT(from_whole.output, Contains("columns read from the run's whole F") &&
                                    Contains(" 0 columns simulated, 123 from the F.h5") &&
                                    Contains("columns from the cache instead"));
  std::ifstream in_whole(artifacts / "study" / "design_study.json");
  const auto table_whole = nlohmann::json::parse(in_whole);
  CHECK(table_whole["designs"][0]["columns_from"] == "F.h5");
  CHECK(table_whole["designs"][0]["columns_simulated"] == 0);
  CHECK(table_whole["designs"][1]["columns_from"] == "column cache");
  CHECK(table_whole["designs"][1]["columns_simulated"].get<int>() > 0);
  CHECK(without_counts(table_whole) == without_counts(table));
}
