// The KAIST / Caltech evaluator: the published Reasonable LAMRs of three detectors on the real
// test-all-20 annotations, and each rule on tiny hand-made cases.
#include <catch2/catch.hpp>
#include <filesystem>

#include "common/core/errors.h"
#include "common/kaist/evaluation.h"
#include "test_helpers.h"

using namespace lwir;
using namespace lwir::kaist;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
BbgtObject object(const std::string& label, double x, double y, double w, double h,
                  int occlusion = 0) {
  BbgtObject o;
  o.label = label;
  o.box = {x, y, w, h};
  o.occlusion = occlusion;
  return o;
}
EvalSetting all_heights() {
  return {"all", 1, 1e30, {0, 1, 2}, EvalSetting::Time::all};
}
}  // namespace

TEST_CASE("the published Reasonable LAMRs come out to 0.01 points", "[kaist-eval]") {
  const fs::path root = LWIR_SOURCE_DIR "/../shared/kaist-eval";
  if (!fs::is_directory(root)) {
    LWIR_SKIP("../shared/kaist-eval absent");
    return;
  }
  const auto ids = read_frame_list((root / "test-all-20.txt").string());
  REQUIRE(ids.size() == 2252);
  const auto truth = read_ground_truth((root / "annotations").string(), ids);
  const auto settings = standard_settings();
  // README of ../shared/kaist-eval: all / day / night, percent.
  const std::vector<std::pair<std::string, std::array<double, 3>>> published = {
      {"MLPD_result.txt", {7.58, 7.95, 6.95}},
      {"MBNet_result.txt", {8.13, 8.28, 7.86}},
      {"MSDS-RCNN_result.txt", {11.34, 10.53, 12.94}}};
  for (const auto& [file, lamr] : published) {
    const auto detections =
        read_aggregated_detections((root / "results" / file).string(), ids.size());
    for (int s = 0; s < 3; ++s) {
      const auto curve = evaluate(truth, detections, settings[std::size_t(s)], EvalImage{});
      CAPTURE(file, settings[std::size_t(s)].name);
      CHECK(std::abs(100 * curve.lamr - lamr[std::size_t(s)]) < 0.005 + 1e-9);
      CHECK(curve.images == (s == 0 ? 2252u : s == 1 ? 1455u : 797u));
    }
  }
}

TEST_CASE("ground-truth rules: labels, border, height and occlusion", "[kaist-eval]") {
  const std::vector<BbgtObject> objects = {
      object("person", 100, 100, 40, 100),     // regular
      object("people", 200, 100, 80, 100),     // ignore label
      object("cyclist", 300, 100, 40, 100),    // ignore label
      object("person", 4, 100, 40, 100),       // x < 5: border
      object("person", 600, 100, 36, 100),     // x + w = 636 > 635: border
      object("person", 595, 100, 40, 100),     // x + w = 635: inside
      object("person", 100, 400, 40, 108),     // y + h = 508 > 507: border
      object("person", 100, 100, 20, 54),      // h < 55 in Reasonable
      object("person", 100, 100, 40, 100, 2),  // heavy occlusion, not in Reasonable
      object("car", 100, 100, 40, 100)};       // neither label: dropped
  const auto reasonable = standard_settings()[0];
  const auto boxes = evaluation_boxes(objects, reasonable, EvalImage{});
  REQUIRE(boxes.size() == 9);
  // Regular boxes come first: the two regular ones (x = 100 and x = 595).
  CHECK_FALSE(boxes[0].ignore);
  CHECK_FALSE(boxes[1].ignore);
  CHECK(boxes[1].box.left == 595);
  for (std::size_t k = 2; k < boxes.size(); ++k) CHECK(boxes[k].ignore);
  // Medium is [45, 115] inclusive, occlusion none only.
  const auto medium = standard_settings()[4];
  CHECK(medium.name == "medium");
  const auto medium_boxes =
      evaluation_boxes({object("person", 100, 100, 20, 45), object("person", 100, 100, 40, 115),
                        object("person", 100, 100, 40, 116), object("person", 100, 100, 20, 60, 1)},
                       medium, EvalImage{});
  CHECK_FALSE(medium_boxes[0].ignore);
  CHECK_FALSE(medium_boxes[1].ignore);
  CHECK(medium_boxes[2].ignore);
  CHECK(medium_boxes[3].ignore);
}

TEST_CASE("matching: IoU 0.5, regular boxes first, ignore regions absorb", "[kaist-eval]") {
  const std::vector<GroundTruthBox> truth = {{{100, 100, 40, 100}, false},
                                             {{300, 100, 100, 100}, true}};
  // IoU of [100,100,40,100] with [110,100,40,100] = 30*100 / (2*4000 - 3000) = 0.6.
  const std::vector<Detection> detections = {
      {{110, 100, 40, 100}, 0.9},  // TP
      {{100, 100, 40, 100}, 0.8},  // the box is taken: FP
      {{310, 110, 40, 40}, 0.7},   // inside the ignore region: absorbed
      {{320, 120, 40, 40}, 0.6},   // absorbed too (many may match an ignore region)
      {{380, 180, 40, 40}, 0.5},   // 1/4 of its area inside the ignore region: FP
      {{500, 100, 40, 100}, 0.4}};
  const auto labels = match_detections(truth, detections);
  CHECK(labels == std::vector<int>{1, 0, -1, -1, 0, 0});
  // Order is by score, not by input position.
  const std::vector<Detection> swapped = {{{100, 100, 40, 100}, 0.5}, {{110, 100, 40, 100}, 0.9}};
  CHECK(match_detections({truth[0]}, swapped) == std::vector<int>{0, 1});
  // IoU exactly 0.5 matches: [100,100,40,100] vs [100,100,20,100]: 2000 / 4000.
  CHECK(match_detections({truth[0]}, {{{100, 100, 20, 100}, 1}}) == std::vector<int>{1});
  CHECK(match_detections({truth[0]}, {{{100, 100, 19, 100}, 1}}) == std::vector<int>{0});
}

TEST_CASE("LAMR: reference points take the last point at or below each FPPI", "[kaist-eval]") {
  // 100 images, 2 regular boxes in image 0; detections: one TP (score 0.9), then FPs.
  std::vector<FrameTruth> frames(100);
  frames[0].objects = {object("person", 100, 100, 40, 100), object("person", 300, 100, 40, 100)};
  std::vector<std::vector<Detection>> detections(100);
  detections[0] = {{{100, 100, 40, 100}, 0.9}};
  for (int k = 1; k <= 10; ++k)
    detections[std::size_t(k)] = {{{100, 100, 40, 100}, 0.9 - 0.01 * k}};
  const auto curve = evaluate(frames, detections, all_heights(), EvalImage{});
  CHECK(curve.images == 100);
  CHECK(curve.regular_boxes == 2);
  // Curve: (0, 0.5), then fppi 0.01 .. 0.10 at miss 0.5. All nine references see miss 0.5.
  for (double miss : curve.reference_miss_rates) CHECK(miss == Approx(0.5));
  CHECK(curve.lamr == Approx(0.5));
  CHECK(curve.final_recall == Approx(0.5));
  // No detection at all: every reference point has miss 1.
  const auto empty =
      evaluate(frames, std::vector<std::vector<Detection>>(100), all_heights(), EvalImage{});
  CHECK(empty.lamr == Approx(1.0));
  // A curve that changes between reference points: FP (0.99), TP (0.9), 4 FPs, TP (0.5).
  std::vector<std::vector<Detection>> stepped(100);
  stepped[1] = {{{100, 100, 40, 100}, 0.99}};
  stepped[0] = {{{100, 100, 40, 100}, 0.9}, {{300, 100, 40, 100}, 0.5}};
  for (int k = 2; k <= 5; ++k) stepped[std::size_t(k)] = {{{100, 100, 40, 100}, 0.8 - 0.01 * k}};
  const auto steps = evaluate(frames, stepped, all_heights(), EvalImage{});
  // fppi/miss: (.01, 1), (.01, .5), (.02 .. .05, .5), (.05, 0). References 10^-2, 10^-1.75 and
  // 10^-1.5 (0.0316) see 0.5; from 10^-1.25 (0.056) on the last point, miss 0 -> 1e-10.
  REQUIRE(steps.reference_miss_rates.size() == 9);
  CHECK(steps.reference_miss_rates[0] == Approx(0.5));
  CHECK(steps.reference_miss_rates[2] == Approx(0.5));
  CHECK(steps.reference_miss_rates[3] == Approx(0.0).margin(1e-12));
  CHECK(steps.lamr == Approx(std::exp((3 * std::log(0.5) + 6 * std::log(1e-10)) / 9)));
}

TEST_CASE("detection files: malformed lines name file and line", "[kaist-eval]") {
  test::ScratchDirectory scratch("kaist-eval");
  test::write_text(scratch / "ok.txt", "1,10,20,30,40,0.9\n2,1,2,3,4,0.5\n");
  const auto detections = read_aggregated_detections((scratch / "ok.txt").string(), 2);
  CHECK(detections[0].size() == 1);
  CHECK(detections[0][0].box.height == 40);
  test::write_text(scratch / "bad.txt", "1,10,20,30,40,0.9\n1,10,20,thirty,40,0.9\n");
  CHECK_THROWS_WITH(read_aggregated_detections((scratch / "bad.txt").string(), 2),
                    Contains("bad.txt:2: field 4 'thirty' is not a number"));
  test::write_text(scratch / "short.txt", "1,10,20,30,40\n");
  CHECK_THROWS_WITH(read_aggregated_detections((scratch / "short.txt").string(), 2),
                    Contains("short.txt:1: expected 6 comma-separated fields"));
  test::write_text(scratch / "range.txt", "3,10,20,30,40,0.9\n");
  CHECK_THROWS_WITH(read_aggregated_detections((scratch / "range.txt").string(), 2),
                    Contains("range.txt:1: image_id 3 is not in 1..2"));
  // Per-image files: label x1 y1 x2 y2 score.
  fs::create_directories(scratch / "per-image");
  test::write_text(scratch / "per-image/set06_V000_I00019.txt", "person 10 20 40 60 0.8\n");
  std::vector<FrameTruth> frames(2);
  frames[0].id = {6, 0, 19};
  frames[1].id = {6, 0, 39};
  const auto per_image = read_per_image_detections((scratch / "per-image").string(), frames);
  REQUIRE(per_image[0].size() == 1);
  CHECK(per_image[0][0].box.width == 30);
  CHECK(per_image[1].empty());
  test::write_text(scratch / "per-image/set06_V000_I00039.txt", "person 10 20 40\n");
  CHECK_THROWS_WITH(read_per_image_detections((scratch / "per-image").string(), frames),
                    Contains("set06_V000_I00039.txt:1: expected 'label x1 y1 x2 y2 score'"));
  // COCO results: 0-based boxes become 1-based.
  test::write_text(scratch / "coco.json",
                   R"([{"image_id": 2, "bbox": [9, 19, 30, 40], "score": 0.7}])");
  const auto coco = read_coco_detections((scratch / "coco.json").string(), {{1, 0}, {2, 1}}, 2);
  REQUIRE(coco[1].size() == 1);
  CHECK(coco[1][0].box.left == 10);
}
