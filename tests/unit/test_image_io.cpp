#include <catch2/catch.hpp>

#include "common/core/errors.h"
#include "common/io/image_io.h"
#include "test_helpers.h"

using namespace lwir::io;
using Catch::Matchers::Contains;

namespace {
Image ramp(int width, int height, int channels) {
  Image image{width, height, channels, {}};
  image.pixels.resize(std::size_t(width) * height * channels);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = float(i % 997) / 996.0f;
  return image;
}
}  // namespace

TEST_CASE("EXR float round trip is exact, and 16- and 8-bit PNG quantise to their step",
          "[image]") {
  lwir::test::ScratchDirectory scratch("image");
  const Image image = ramp(127, 91, 1);
  const struct {
    const char* name;
    SampleFormat format;
    double tolerance;
  } cases[] = {{"a.exr", SampleFormat::float32, 0.0},
               {"a.png", SampleFormat::uint16, 0.5 / 65535 + 1e-7},
               {"b.png", SampleFormat::uint8, 0.5 / 255 + 1e-7},
               {"a.tif", SampleFormat::uint16, 0.5 / 65535 + 1e-7}};
  for (const auto& test_case : cases) {
    INFO(test_case.name);
    const auto path = (scratch / test_case.name).string();
    write_image(path, image, test_case.format);
    const Image back = read_image(path);
    REQUIRE(back.width == 127);
    REQUIRE(back.height == 91);
    REQUIRE(back.channels == 1);
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
      REQUIRE(std::abs(back.pixels[i] - image.pixels[i]) <= test_case.tolerance);
  }
}

TEST_CASE("unreadable images are reported with their path", "[image]") {
  lwir::test::ScratchDirectory scratch("image-bad");
  lwir::test::write_text(scratch / "broken.png", "not a png");
  CHECK_THROWS_WITH(read_image((scratch / "broken.png").string()), Contains("broken.png"));
  CHECK_THROWS_AS(read_image((scratch / "absent.exr").string()), lwir::RuntimeError);
}

TEST_CASE("preview helpers map and upscale", "[image]") {
  const Image grey = grey_image({-1.0f, 0.0f, 0.5f, 2.0f}, 2, 2, 0.0f, 1.0f);
  CHECK(grey.pixels == std::vector<float>{0.0f, 0.0f, 0.5f, 1.0f});
  const Image large = upscale_nearest(grey, 3);
  CHECK(large.width == 6);
  CHECK(large.at(5, 5) == 1.0f);
  CHECK(large.at(0, 2) == 0.0f);
  CHECK(large.at(3, 0) == 0.5f);
}
