// KAIST building blocks: bbGt parsing, frame keys and splits, crop geometry, the labelling rules
// of the lensless dataset, the crop resize and the sample generator.
#include <catch2/catch.hpp>
#include <filesystem>

#include "common/core/errors.h"
#include "common/kaist/bbgt.h"
#include "common/kaist/coco.h"
#include "common/kaist/crop_annotations.h"
#include "common/kaist/crop_images.h"
#include "common/kaist/kaist_layout.h"
#include "common/kaist/sample_generator.h"
#include "common/kaist/synth_config.h"
#include "test_helpers.h"

using namespace lwir;
using namespace lwir::kaist;
using Catch::Matchers::Contains;

namespace {
BbgtObject person(double left, double top, double width, double height, int occlusion = 0,
                  Box visible = {}) {
  BbgtObject o;
  o.label = "person";
  o.box = {left, top, width, height};
  o.occlusion = occlusion;
  o.visible = visible;
  return o;
}
const std::filesystem::path kaist_sample = LWIR_SOURCE_DIR "/../shared/kaist-sample";
}  // namespace

TEST_CASE("bbGt files parse, round-trip, and malformed lines name file and line", "[kaist]") {
  const auto objects = parse_bbgt(
      "% bbGt version=3\nperson 64 241 71 189 0 0 0 0 0 0 0\n\npeople 1 2 3 4 1 0 0 0 0 1 0\n",
      "a.txt");
  REQUIRE(objects.size() == 2);
  CHECK(objects[0].box.left == 64);
  CHECK(objects[0].box.height == 189);
  CHECK(objects[1].label == "people");
  CHECK(objects[1].ignore == 1);
  const auto again = parse_bbgt(format_bbgt(objects), "b.txt");
  CHECK(again[1].box.width == 3);
  CHECK(parse_bbgt("% bbGt version=3\noccluded person 1 2 3 4 2 0 0 0 0 0 0\n", "c")[0].label ==
        "occluded person");
  CHECK_THROWS_WITH(parse_bbgt("% bbGt version=3\nperson 1 2 3\n", "bad.txt"),
                    Contains("bad.txt:2: expected a label and 11 numbers"));
  CHECK_THROWS_WITH(parse_bbgt("% bbGt version=3\nperson 1 2 x 4 0 0 0 0 0 0 0\n", "bad.txt"),
                    Contains("bad.txt:2: field 4 'x' is not a number"));
  CHECK_THROWS_WITH(parse_bbgt("% something else\n", "bad.txt"), Contains("bad.txt:1"));
}

TEST_CASE("real KAIST annotations parse", "[kaist]") {
  if (!std::filesystem::is_directory(kaist_sample)) {
    LWIR_SKIP("../shared/kaist-sample absent");
    return;
  }
  const auto frames = find_frames(kaist_sample.string());
  REQUIRE(frames.size() == 9);
  std::size_t persons = 0;
  for (const auto& frame : frames) {
    CHECK_FALSE(frame.visible.empty());
    CHECK_FALSE(frame.annotation.empty());
    CHECK_FALSE(frame.id.train());
    for (const auto& object : read_bbgt(frame.annotation)) persons += object.label == "person";
  }
  CHECK(persons > 9);
  const auto first = read_bbgt((kaist_sample / "annotations/set08/V000/I02159.txt").string());
  REQUIRE(first.size() == 2);
  CHECK(first[0].box.left == 64);
  CHECK(first[1].box.width == 67);
}

TEST_CASE("frame keys, splits, day/night and strides follow KAIST", "[kaist]") {
  const auto id = parse_frame_key("images/set06/V001/lwir/I00459.jpg");
  REQUIRE(id);
  CHECK(id->key() == "set06/V001/I00459");
  CHECK(parse_frame_key("set09_V000_I01139.txt")->flat_key() == "set09_V000_I01139");
  CHECK_FALSE(parse_frame_key("nothing here"));
  CHECK(FrameId{5, 0, 0}.train());
  CHECK_FALSE(FrameId{6, 0, 0}.train());
  CHECK(FrameId{2, 0, 0}.day());
  CHECK_FALSE(FrameId{3, 0, 0}.day());
  CHECK(FrameId{8, 0, 0}.day());
  CHECK_FALSE(FrameId{9, 0, 0}.day());
  CHECK(keep_by_stride({6, 0, 19}, 2, 20));
  CHECK_FALSE(keep_by_stride({6, 0, 20}, 2, 20));
  CHECK(keep_by_stride({6, 0, 39}, 2, 20));
  CHECK(keep_by_stride({0, 0, 1}, 2, 20));
  CHECK_FALSE(keep_by_stride({0, 0, 2}, 2, 20));
}

TEST_CASE("default crops: two regions of the lower half with the sensor's aspect", "[kaist]") {
  SynthConfig config;
  const auto crops = frame_crops(config, 640, 512, 127, 91);
  REQUIRE(crops.size() == 2);
  CHECK(crops[0].height == 256);
  CHECK(crops[0].width == 357);  // round(256 * 127 / 91)
  CHECK(crops[0].top == 256);
  CHECK(crops[0].left == 0);
  CHECK(crops[1].left == 640 - 357);
  config.crops = {10, 20, 300, 200};
  CHECK(frame_crops(config, 640, 512, 127, 91)[0].top == 20);
  config.crops = {400, 20, 300, 200};
  CHECK_THROWS_WITH(frame_crops(config, 640, 512, 127, 91), Contains("exceeds the 640x512"));
}

TEST_CASE("annotations follow the crop: clip, scale, ignore, drop, occlusion", "[kaist]") {
  const CropRegion crop{100, 200, 200, 100};  // scaled 0.5 into 100 x 50
  const CropLabelRules rules;
  BbgtObject cyclist = person(150, 230, 20, 40);
  cyclist.label = "cyclist";
  BbgtObject group = person(180, 230, 40, 40);
  group.label = "people";
  const std::vector<BbgtObject> objects = {
      person(121, 221, 40, 60),                         // inside: 1-based 121 -> 0-based 120
      person(281, 221, 40, 60),                         // 1/2 inside -> kept (fraction 0.5)
      person(291, 221, 40, 60),                         // 1/4 inside -> ignore
      person(501, 221, 40, 60),                         // outside -> dropped
      person(201, 221, 40, 60, 0, {201, 221, 40, 20}),  // 2/3 hidden -> occluded_person
      person(201, 221, 40, 60, 0, {201, 221, 40, 40}),  // 1/3 hidden -> person
      person(141, 221, 40, 60, 2),                      // level 2 without a visible box -> occluded
      cyclist, group,
      // 0.6 px of it inside the crop's top edge: 0.3 px high in the crop, which bbGt's whole
      // pixels would write with zero height -> dropped, not kept as a zero-area ignore region
      person(201, 141, 40, 60.6)};
  const auto mapped = map_to_crop(objects, crop, 100, 50, rules);
  REQUIRE(mapped.size() == 8);
  CHECK(mapped[0].box.left == Approx(11));  // (120 - 100) * 0.5 + 1
  CHECK(mapped[0].box.top == Approx(11));
  CHECK(mapped[0].box.width == Approx(20));
  CHECK(mapped[0].box.height == Approx(30));
  CHECK(is_regular(mapped[0]));
  CHECK(mapped[1].ignore == 0);
  CHECK(mapped[1].box.width == Approx(10));  // clipped at the crop's right edge
  CHECK(mapped[2].ignore == 1);
  CHECK(mapped[3].label == "occluded_person");
  CHECK(is_regular(mapped[3]));
  CHECK(mapped[3].visible.height == Approx(10));
  CHECK(mapped[4].label == "person");
  CHECK(mapped[5].label == "occluded_person");
  CHECK(mapped[6].ignore == 1);
  CHECK(mapped[7].ignore == 1);
  CHECK(coco_category(mapped[3].label) == 2);
}

TEST_CASE("crops are resized by area averaging", "[kaist]") {
  io::Image image{8, 4, 1, std::vector<float>(32)};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) image.at(y, x) = float((x + y) % 2);  // checkerboard
  const auto half = crop_channel(image, 0, {0, 0, 8, 4}, 4, 2);
  for (double value : half) CHECK(value == Approx(0.5));
  const auto piece = crop_channel(image, 0, {1, 0, 1, 1}, 1, 1);
  CHECK(piece[0] == Approx(1.0));
}

TEST_CASE("the KAIST-layout sample generator writes the exact formats", "[kaist]") {
  test::ScratchDirectory scratch("kaist-sample");
  SampleConfig config;
  config.frames_per_video = 3;
  const auto summary = write_kaist_sample(scratch.path().string(), config, 5);
  CHECK(summary.frames == 12);
  const auto frames = find_frames(scratch.path().string());
  REQUIRE(frames.size() == 12);
  int persons = 0, occluded = 0, ignore = 0;
  for (const auto& frame : frames) {
    REQUIRE_FALSE(frame.annotation.empty());
    const auto lwir = io::read_image(frame.lwir);
    CHECK(lwir.width == 640);
    CHECK(lwir.height == 512);
    for (const auto& object : read_bbgt(frame.annotation)) {
      persons += object.label == "person";
      occluded += object.has_visible_box();
      ignore += object.label == "people" || object.label == "cyclist";
      CHECK(object.box.right() <= 641);
    }
  }
  CHECK(persons == summary.persons);
  CHECK(occluded > 0);
  CHECK(ignore == summary.ignore_regions);
  CHECK(frames.front().id.key() == "set00/V000/I00001");
}
