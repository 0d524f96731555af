// lwir-kaist-sample and lwir-kaist-synth end to end on a tiny camera: the dataset's files, COCO
// and bbGt agree, reruns skip finished frames, a config change rebuilds, a lost frame is redone,
// bad input names file and line, and the real KAIST sample runs when present.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/kaist/bbgt.h"
#include "common/kaist/kaist_layout.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

struct TinyKaistRun {
  test::ScratchDirectory scratch{"kaist-synth"};
  fs::path config = scratch / "tiny.json";
  fs::path artifacts = scratch / "artifacts";
  fs::path dataset = artifacts / "kaist-synth";

  void write_config(const std::string& synth) const {
    auto tiny = test::tiny_camera_config();
    tiny["ustar"]["max_iterations"] = 100;
    tiny["kaist_sample"] = test::json_members(R"("frames_per_video": 3)");
    tiny["kaist_synth"] =
        test::json_members(R"("train_stride": 1, "test_stride": 1, "pack": true)" + synth);
    test::write_text(config, tiny.dump(2));
  }
  std::string command(const std::string& stage) const {
    return test::stage_binary(stage) + " --config " + config.string() + " --artifacts " +
           artifacts.string();
  }
  void prepare(const std::string& synth = "") const {
    write_config(synth);
    for (const char* stage :
         {"ura", "fzp-mask", "kirchhoff-sim", "tikhonov", "bfgs-fit", "kaist-sample"}) {
      const auto result = test::run_command(command(stage));
      INFO(result.output);
      REQUIRE(result.exit_code == 0);
    }
  }
  nlohmann::json json(const fs::path& path) const {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
  }
};

}  // namespace

TEST_CASE("lwir-kaist-synth builds the lensless dataset and resumes", "[kaist]") {
  TinyKaistRun run;
  run.prepare();
  auto result = test::run_command(run.command("kaist-synth"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  // 4 sets x 3 frames, 2 crops each; every modality and the annotation per crop.
  const auto frames = kaist::find_frames((run.artifacts / "kaist-sample").string());
  REQUIRE(frames.size() == 12);
  std::size_t objects = 0;
  for (const auto& frame : frames)
    for (int crop = 0; crop < 2; ++crop) {
      const std::string video = fmt::format("set{:02d}/V{:03d}", frame.id.set, frame.id.video);
      const std::string stem = fmt::format("I{:05d}_c{}", frame.id.frame, crop);
      for (const char* modality : {"visible", "lwir", "lwir_lensless"})
        CHECK(fs::exists(run.dataset / "images" / video / modality / (stem + ".png")));
      CHECK(fs::exists(run.dataset / "images" / video / "lwir_lensless" / (stem + ".exr")));
      objects +=
          kaist::read_bbgt((run.dataset / "annotations" / video / (stem + ".txt")).string()).size();
    }
  const auto train = run.json(run.dataset / "coco/train.json");
  const auto test = run.json(run.dataset / "coco/test.json");
  CHECK(train["images"].size() == 12);
  CHECK(test["images"].size() == 12);
  CHECK(train["annotations"].size() + test["annotations"].size() == objects);
  CHECK(train["categories"].size() == 5);
  const auto manifest = run.json(run.dataset / "manifest.json");
  CHECK(manifest["splits"]["train"]["frames"] == 6);
  CHECK(manifest["splits"]["test"]["crops"] == 12);
  CHECK(fs::exists(run.dataset / "pack/train.h5"));

  // The dataset's COCO ground truth evaluates: its own regular boxes as detections miss nothing.
  nlohmann::json perfect = nlohmann::json::array();
  for (const auto& annotation : test["annotations"])
    if (annotation["ignore"] == 0)
      perfect.push_back(
          {{"image_id", annotation["image_id"]}, {"bbox", annotation["bbox"]}, {"score", 1.0}});
  test::write_text(run.scratch / "perfect.json", perfect.dump());
  test::write_text(run.scratch / "eval.json",
                   nlohmann::json{{"kaist_eval",
                                   {{"ground_truth", (run.dataset / "coco/test.json").string()},
                                    {"detections", {(run.scratch / "perfect.json").string()}}}}}
                       .dump());
  result = test::run_command(test::stage_binary("kaist-eval") + " --config " +
                             (run.scratch / "eval.json").string() + " --artifacts " +
                             (run.scratch / "eval").string());
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("height scale 0.012"));  // 3 / 256 for the 7 x 3 camera
  CHECK_THAT(result.output, Contains("occlusion-none 0.00"));

  // A rerun skips everything; a lost frame is redone; a config change rebuilds.
  result = test::run_command(run.command("kaist-synth"));
  CHECK_THAT(result.output, Contains("12 already done, 0 to make"));
  fs::remove(run.dataset / "annotations/set03/V000/I00003_c1.txt");
  result = test::run_command(run.command("kaist-synth"));
  CHECK_THAT(result.output, Contains("11 already done, 1 to make"));
  CHECK(fs::exists(run.dataset / "annotations/set03/V000/I00003_c1.txt"));
  run.write_config(R"(, "occluded_fraction": 0.7)");
  result = test::run_command(run.command("kaist-synth"));
  CHECK_THAT(result.output, Contains("rebuilding"));
  CHECK_THAT(result.output, Contains("0 already done, 12 to make"));

  // The LWIR grey as temperature (issue 36): 0 = 293 K, 255 = 313 K, the scene's own mapping,
  // so grey 0 and 1 are scene 0 and 1 and grey 0.5 (303 K) lies below 0.5 (band radiance is
  // convex in temperature); the lwir crops are the same, the manifest records the rule; a
  // reversed pair is refused naming the key.
  const auto lwir_png = run.dataset / "images" /
                        fmt::format("set{:02d}/V{:03d}", frames[0].id.set, frames[0].id.video) /
                        "lwir" / fmt::format("I{:05d}_c0.png", frames[0].id.frame);
  REQUIRE(fs::exists(lwir_png));
  const auto before = test::read_text(lwir_png);
  run.write_config(R"(, "occluded_fraction": 0.7, "lwir_kelvin": [293, 313])");
  result = test::run_command(run.command("kaist-synth"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("0 already done, 12 to make"));
  const auto at = result.output.find("grey 0.5 (303 K) is scene value ");
  REQUIRE(at != std::string::npos);
  const double middle = std::stod(result.output.substr(at + 32, 6));
  CHECK(middle > 0.45);
  CHECK(middle < 0.5);
  CHECK(test::read_text(lwir_png) == before);
  const auto kelvin_manifest = run.json(run.dataset / "manifest.json");
  CHECK(kelvin_manifest["lwir_kelvin"]["grey_255_k"] == 313.0);
  run.write_config(R"(, "lwir_kelvin": [313, 293])");
  result = test::run_command(run.command("kaist-synth"));
  CHECK(result.exit_code == 2);
  CHECK_THAT(result.output, Contains("kaist_synth.lwir_kelvin"));
}

TEST_CASE("lwir-kaist-synth: malformed annotations and missing pairs", "[kaist]") {
  TinyKaistRun run;
  run.prepare();
  const fs::path root = run.scratch / "kaist";
  fs::copy(run.artifacts / "kaist-sample", root, fs::copy_options::recursive);
  {
    std::ofstream out(root / "annotations/set06/V000/I00003.txt", std::ios::app);
    out << "person 1 2 three 4 0 0 0 0 0 0 0\n";
  }
  run.write_config(fmt::format(R"(, "kaist_root": "{}")", root.string()));
  auto result = test::run_command(run.command("kaist-synth"));
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("set06/V000/I00003.txt:"));
  CHECK_THAT(result.output, Contains("'three' is not a number"));
  fs::remove(root / "images/set09/V000/visible/I00001.jpg");
  run.write_config(fmt::format(R"(, "kaist_root": "{}", "skip_bad": true)", root.string()));
  result = test::run_command(run.command("kaist-synth"));
  INFO(result.output);
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("no visible counterpart"));
  const auto manifest = run.json(run.dataset / "manifest.json");
  CHECK(manifest["frames_skipped"] == 2);
}

TEST_CASE("lwir-kaist-synth on the real KAIST sample", "[kaist]") {
  const fs::path shared = LWIR_SOURCE_DIR "/../shared/kaist-sample";
  if (!fs::is_directory(shared)) {
    LWIR_SKIP("../shared/kaist-sample absent");
    return;
  }
  TinyKaistRun run;
  run.prepare();
  run.write_config(fmt::format(R"(, "kaist_root": "{}")", fs::absolute(shared).string()));
  const auto result = test::run_command(run.command("kaist-synth"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  const auto manifest = run.json(run.dataset / "manifest.json");
  CHECK(manifest["splits"]["test"]["frames"] == 9);
  CHECK(manifest["splits"]["test"]["crops"] == 18);
  CHECK(manifest["splits"]["test"]["labels"].get<int>() > 5);
  CHECK(manifest["splits"]["test"]["day_frames"] == 4);
}
