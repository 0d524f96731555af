// lwir-misalignment on the tiny camera: CW-SSIM against the assembly error and the tolerance.
#include <catch2/catch.hpp>

#include "kirchhoff_test_run.h"

using namespace lwir;
using namespace lwir::test::kirchhoff;
using Catch::Matchers::Contains;

TEST_CASE("lwir-misalignment: CW-SSIM falls with the error and the tolerance is reported",
          "[kirchhoff]") {
  TinyRun run;
  auto config = test::tiny_camera_config();
  config["misalignment"] = test::json_members(
      R"("offsets_um": [0, 20, 60], "gap_changes_um": [0, 40], "rolls_deg": [0, 2])");
  test::write_text(run.config, config.dump(2));
  for (const char* stage : {"ura", "fzp-mask", "kirchhoff-sim", "tikhonov", "bfgs-fit"})
    REQUIRE(test::run_command(run.command(stage)).exit_code == 0);
  const auto result = test::run_command(run.command("misalignment"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("offset_um = 0: CW-SSIM 1.0000"));
  std::ifstream in(run.artifacts / "misalignment.json");
  const auto table = nlohmann::json::parse(in);
  const auto offsets = table["offset_um"]["cw_ssim"].get<std::vector<double>>();
  REQUIRE(offsets.size() == 3);
  CHECK(offsets[1] < offsets[0]);
  CHECK(offsets[2] < offsets[1]);
  CHECK(table["gap_change_um"]["cw_ssim"][1].get<double>() < 1.0);
  // In kelvin: no change at 0, a change growing with the offset; the error from the truth at
  // 0 is the nominal camera's own.
  const auto change_k = table["offset_um"]["rms_change_k"].get<std::vector<double>>();
  const auto error_k = table["offset_um"]["rms_error_k"].get<std::vector<double>>();
  REQUIRE(change_k.size() == 3);
  CHECK(change_k[0] == 0.0);
  CHECK(change_k[1] > 0.0);
  CHECK(change_k[2] > change_k[1]);
  CHECK(error_k[0] > 0.0);
  CHECK(error_k[2] > error_k[0]);
  CHECK(std::filesystem::exists(run.artifacts / "misalignment.png"));
  {
    // Its real inputs, and a data hash that covers the table (not the hash of nothing).
    const auto artifact =
        io::Hdf5File::open_read_only((run.artifacts / "misalignment.h5").string());
    const auto inputs = nlohmann::json::parse(artifact.string_attribute("/", "inputs"));
    std::vector<std::string> stages;
    for (const auto& input : inputs) stages.push_back(input.at("stage").get<std::string>());
    CHECK(stages == std::vector<std::string>{"fzp-mask", "kirchhoff-sim", "bfgs-fit"});
    CHECK(artifact.string_attribute("/", "data_sha256") !=
          "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    CHECK(artifact.exists("/table"));
  }
  // Four perturbed cameras x 21 columns (the lace covers the whole grid by default).
  CHECK_THAT(result.output, Contains("84 columns simulated, 0 from the column cache"));

  // A rerun reuses every cached column and scores the same; shards fill the cache between them.
  const auto again = test::run_command(run.command("misalignment"));
  REQUIRE(again.exit_code == 0);
  CHECK_THAT(again.output, Contains("0 columns simulated, 84 from the column cache"));
  std::ifstream in_again(run.artifacts / "misalignment.json");
  CHECK(nlohmann::json::parse(in_again) == table);
  std::filesystem::remove_all(run.artifacts / "column_cache");
  const auto first = test::run_command(run.command("misalignment", "--shard 0/2"));
  INFO(first.output);
  REQUIRE(first.exit_code == 0);
  CHECK_THAT(first.output, Contains("shard 0/2: 42 columns simulated, 0 from the column cache"));
  const auto second = test::run_command(run.command("misalignment", "--shard 1/2"));
  CHECK(second.exit_code == 0);
  CHECK_THAT(second.output, Contains("shard 1/2: 42 columns simulated, 0 from the column cache"));
  const auto scored = test::run_command(run.command("misalignment"));
  CHECK_THAT(scored.output, Contains("0 columns simulated, 84 from the column cache"));
  std::ifstream in_scored(run.artifacts / "misalignment.json");
  CHECK(nlohmann::json::parse(in_scored) == table);
  // A damaged cache entry is recomputed, not trusted, and the scores stay the same.
  std::size_t entries = 0;
  for (const auto& item :
       std::filesystem::recursive_directory_iterator(run.artifacts / "column_cache"))
    if (item.is_regular_file() && entries++ == 0) test::write_text(item.path(), "not HDF5");
  CHECK(entries == 84);
  const auto damaged = test::run_command(run.command("misalignment"));
  INFO(damaged.output);
  REQUIRE(damaged.exit_code == 0);
  CHECK_THAT(damaged.output, Contains("1 columns simulated, 83 from the column cache"));
  std::ifstream in_damaged(run.artifacts / "misalignment.json");
  CHECK(nlohmann::json::parse(in_damaged) == table);
  // A bounded target needs only its patch's columns: 4 cameras x 5 x 3.
  config["misalignment"]["target_cells"] = {5, 3};
  test::write_text(run.config, config.dump(2));
  std::filesystem::remove_all(run.artifacts / "column_cache");
  const auto bounded = test::run_command(run.command("misalignment"));
  INFO(bounded.output);
  REQUIRE(bounded.exit_code == 0);
  CHECK_THAT(bounded.output, Contains("60 columns simulated, 0 from the column cache; target 5x3"));
  config["misalignment"]["target_cells"] = {9, 3};
  test::write_text(run.config, config.dump(2));
  const auto too_big = test::run_command(run.command("misalignment"));
  CHECK(too_big.exit_code == 2);
  CHECK_THAT(too_big.output,
             Contains("misalignment.target_cells: 9x3 cells exceed the camera's 7x3"));
  config["misalignment"].erase("target_cells");
  test::write_text(run.config, config.dump(2));
  const auto bad_shard = test::run_command(run.command("misalignment", "--shard 2/2"));
  CHECK(bad_shard.exit_code == 2);
  CHECK_THAT(bad_shard.output, Contains("--shard: '2/2' is not I/N"));
}
