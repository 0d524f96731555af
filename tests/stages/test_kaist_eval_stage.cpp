// lwir-kaist-eval end to end on the real KAIST test-all-20 annotations: the table, the CSV and
// the plots (skipped when ../shared/kaist-eval is absent).
#include <catch2/catch.hpp>
#include <filesystem>

#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("lwir-kaist-eval writes the table, the CSV and the plots", "[kaist-eval]") {
  const fs::path root = LWIR_SOURCE_DIR "/../shared/kaist-eval";
  if (!fs::is_directory(root)) {
    LWIR_SKIP("../shared/kaist-eval absent");
    return;
  }
  test::ScratchDirectory scratch("kaist-eval-tool");
  fs::copy_file(root / "results/MBNet_result.txt", scratch / "detections.txt");
  test::write_text(scratch / "eval.json", R"({"kaist_eval": {
      "ground_truth": ")" + (root / "annotations").string() +
                                              R"(",
      "frame_list": ")" + (root / "test-all-20.txt").string() +
                                              R"(",
      "detections": [")" + (scratch / "detections.txt").string() +
                                              R"("],
      "names": ["MBNet"]}})");
  const auto result = test::run_command(test::stage_binary("kaist-eval") + " --config " +
                                        (scratch / "eval.json").string() + " --artifacts " +
                                        (scratch / "out").string());
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(result.output,
             Contains("MBNet: reasonable-all 8.13 reasonable-day 8.28 reasonable-night 7.86"));
  CHECK(fs::exists(scratch / "out/kaist_eval.csv"));
  CHECK(fs::exists(scratch / "out/kaist_eval_reasonable-all.png"));
  CHECK(fs::file_size(scratch / "out/kaist_eval_reasonable-all.png") > 10000);

  // Its inputs are dependencies by content: the same call again computes nothing; another
  // detector's results under the same file name are evaluated again.
  const std::string command = test::stage_binary("kaist-eval") + " --config " +
                              (scratch / "eval.json").string() + " --artifacts " +
                              (scratch / "out").string();
  const auto again = test::run_command(command);
  INFO(again.output);
  CHECK(again.exit_code == 0);
  CHECK_THAT(again.output, Contains("up to date") && !Contains("MBNet: reasonable-all"));
  fs::copy_file(root / "results/MLPD_result.txt", scratch / "detections.txt",
                fs::copy_options::overwrite_existing);
  const auto changed = test::run_command(command);
  INFO(changed.output);
  CHECK(changed.exit_code == 0);
  CHECK_THAT(changed.output, Contains("MBNet: reasonable-all 7.58"));
}
