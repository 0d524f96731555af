// lwir-sensor-sim and lwir-reconstruct end to end on a tiny camera: the raw path through the NUC,
// image-file inputs, and the error paths (wrong size, channels, NaN, missing NUC).
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "common/core/sha256.h"
#include "common/io/hdf5_file.h"
#include "common/io/image_io.h"
#include "common/recon/scenes.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;

namespace {

struct TinyCamera {
  test::ScratchDirectory scratch{"reconstruct"};
  std::filesystem::path config = scratch / "tiny.json";
  std::filesystem::path artifacts = scratch / "artifacts";
  int width = 7, height = 3;

  void write_config(const std::string& reconstruct) const {
    auto tiny = test::tiny_camera_config();
    tiny["noise"]["relative_sigma"] = 0.0001;
    tiny["ustar"] = test::json_members(R"("max_iterations": 300, "terms": 2)");
    tiny["sensor_sim"] =
        test::json_members(R"("test_scenes": 6, "kaist_root": "", "flat_frames": 4, )"
                           R"("lace_target": true)");
    tiny["flat_field"] = test::json_members(R"("cold_level": 1, "hot_level": 10)");
    tiny["reconstruct"] = test::json_members(reconstruct);
    test::write_text(config, tiny.dump(2));
  }
  std::string command(const std::string& stage, const std::string& extra = "") const {
    return test::stage_binary(stage) + " --config " + config.string() + " --artifacts " +
           artifacts.string() + " " + extra;
  }
  void prepare() const {
    write_config(R"("input_kind": "raw")");
    for (const char* stage :
         {"ura", "fzp-mask", "kirchhoff-sim", "tikhonov", "bfgs-fit", "sensor-sim"}) {
      const auto result = test::run_command(command(stage));
      INFO(result.output);
      REQUIRE(result.exit_code == 0);
    }
  }
  // The simulated binned sensor images, frame k.
  std::vector<float> sensor_frame(std::size_t k) const {
    const auto all = io::Hdf5File::open_read_only((artifacts / "sensor.h5").string())
                         .read<float>("/sensor")
                         .data;
    const std::size_t n = std::size_t(width) * height;
    return {all.begin() + std::ptrdiff_t(k * n), all.begin() + std::ptrdiff_t((k + 1) * n)};
  }
};

// The mean PSNR with peak 1; checks that each frame's range-based PSNR is below it (the scenes
// lie in [0, 1], so their range is at most 1).
double mean_psnr(const std::filesystem::path& manifest) {
  const auto file = io::Hdf5File::open_read_only(manifest.string());
  const auto psnr = file.read<double>("/psnr_peak1_db").data;
  const auto against_range = file.read<double>("/psnr_range_db").data;
  REQUIRE(against_range.size() == psnr.size());
  double sum = 0;
  for (std::size_t k = 0; k < psnr.size(); ++k) {
    CHECK(against_range[k] <= psnr[k] + 1e-12);
    sum += psnr[k];
  }
  return sum / double(psnr.size());
}

}  // namespace

TEST_CASE("lwir-reconstruct: raw frames through the NUC match the binned path", "[reconstruct]") {
  TinyCamera camera;
  camera.prepare();
  auto result = test::run_command(camera.command("reconstruct"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  CHECK(std::filesystem::exists(camera.artifacts / "nuc.h5"));
  CHECK(std::filesystem::exists(camera.artifacts / "reconstruct/sensor_raw.h5"));
  CHECK(std::filesystem::exists(camera.artifacts / "reconstruct/sensor_raw/frame_00000.png"));
  const double raw_psnr = mean_psnr(camera.artifacts / "reconstruct.h5");
  {
    // sensor_sim.lace_target appends the misalignment study's lace as the last scene.
    const auto sensor = io::Hdf5File::open_read_only((camera.artifacts / "sensor.h5").string());
    const auto names = nlohmann::json::parse(sensor.string_attribute("/", "scenes"));
    REQUIRE(names.size() == 7);
    CHECK(names.back() == "lace");
    const auto truth = sensor.read<float>("/truth");
    REQUIRE(truth.shape == io::Shape{7, 3, 7});
    const auto lace = recon::lace_target(7, 3);
    for (std::size_t k = 0; k < lace.size(); ++k)
      CHECK(truth.data[6 * lace.size() + k] == Approx(lace[k]).margin(1e-6));
    // CW-SSIM is scored per frame; a 7 x 3 grid is under its 9-cell minimum: NaN, not a number.
    const auto manifest =
        io::Hdf5File::open_read_only((camera.artifacts / "reconstruct.h5").string());
    const auto cw = manifest.read<double>("/cw_ssim").data;
    REQUIRE(cw.size() == 7);
    for (double value : cw) CHECK(std::isnan(value));
  }
  // The same frames already binned (no NUC): the raw path must lose almost nothing.
  camera.write_config(R"("input_kind": "binned")");
  result = test::run_command(camera.command("reconstruct"));
  REQUIRE(result.exit_code == 0);
  const double binned_psnr = mean_psnr(camera.artifacts / "reconstruct.h5");
  // The tiny 7 x 3 camera reconstructed its six procedural scenes at about 16.5 dB; the lace
  // joined them in session 13.
  CHECK(binned_psnr > 12);
  CHECK(raw_psnr == Approx(binned_psnr).margin(0.5));

  // The truth records its kelvin scale (293 K to 313 K by default), so each reconstruction is
  // also scored as a temperature map: its RMS error in K is the error in scene units times the
  // scale's local slope, which lies near 20 K per unit (the band radiance is not linear in T:
  // about 22 K per unit at 293 K and 18 at 313 K on 8-14 um), and the range of a scene that
  // spans [0, 1] is 20 K.
  CHECK_THAT(result.output, Contains("as temperature maps: RMS error"));
  const auto sensor = io::Hdf5File::open_read_only((camera.artifacts / "sensor.h5").string());
  const auto scale = nlohmann::json::parse(sensor.string_attribute("/", "scene_kelvin"));
  CHECK(scale["zero_k"] == 293);
  CHECK(scale["one_k"] == 313);
  const auto truth = sensor.read<float>("/truth").data;
  const auto scenes =
      io::Hdf5File::open_read_only((camera.artifacts / "reconstruct/sensor_sensor.h5").string())
          .read<float>("/scene")
          .data;
  const auto manifest =
      io::Hdf5File::open_read_only((camera.artifacts / "reconstruct.h5").string());
  const auto rmse_k = manifest.read<double>("/rmse_k").data;
  const auto range_k = manifest.read<double>("/range_k").data;
  const auto psnr_k = manifest.read<double>("/psnr_kelvin_range_db").data;
  REQUIRE(rmse_k.size() == 7);
  REQUIRE(scenes.size() == truth.size());
  const std::size_t n = std::size_t(camera.width) * camera.height;
  for (std::size_t k = 0; k < rmse_k.size(); ++k) {
    double sum = 0, low = 1e9, high = -1e9;
    for (std::size_t p = 0; p < n; ++p) {
      sum += std::pow(double(scenes[k * n + p]) - truth[k * n + p], 2);
      low = std::min(low, double(truth[k * n + p]));
      high = std::max(high, double(truth[k * n + p]));
    }
    const double rmse_units = std::sqrt(sum / double(n));
    CAPTURE(k, rmse_units, rmse_k[k], range_k[k], low, high);
    CHECK(rmse_k[k] / rmse_units > 15);
    CHECK(rmse_k[k] / rmse_units < 26);
    CHECK(range_k[k] / (high - low) > 17);
    CHECK(range_k[k] / (high - low) < 23);
    CHECK(psnr_k[k] == Approx(20 * std::log10(range_k[k] / rmse_k[k])));
  }
}

TEST_CASE("lwir-reconstruct: image inputs, bad frames and a missing NUC", "[reconstruct]") {
  TinyCamera camera;
  camera.prepare();
  const auto in = camera.scratch / "frames";
  std::filesystem::create_directories(in / "day");
  const io::Image good{camera.width, camera.height, 1, camera.sensor_frame(0)};
  io::write_image((in / "day/good.exr").string(), good, io::SampleFormat::float32);
  camera.write_config(fmt::format(R"("input": "{}")", in.string()));
  auto result = test::run_command(camera.command("reconstruct"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  const auto scene = io::read_image((camera.artifacts / "reconstruct/day/good.exr").string());
  CHECK(scene.width == camera.width);
  CHECK(std::filesystem::exists(camera.artifacts / "reconstruct/day/good.png"));

  SECTION("a frame of the wrong size stops the stage, or is skipped and counted") {
    io::write_image((in / "small.exr").string(), io::Image{5, 3, 1, std::vector<float>(15, 1.0f)},
                    io::SampleFormat::float32);
    result = test::run_command(camera.command("reconstruct"));
    CHECK(result.exit_code == 1);
    CHECK_THAT(result.output, Contains("small.exr: is 5x3, expected 7x3"));
    camera.write_config(fmt::format(R"("input": "{}", "skip_bad": true)", in.string()));
    result = test::run_command(camera.command("reconstruct"));
    CHECK(result.exit_code == 0);
    const auto manifest =
        io::Hdf5File::open_read_only((camera.artifacts / "reconstruct.h5").string());
    CHECK(manifest.int_attribute("/", "skipped") == 1);
    CHECK(manifest.int_attribute("/", "frames") == 1);
  }
  SECTION("a three-channel frame is refused") {
    io::write_image((in / "rgb.exr").string(),
                    io::Image{camera.width, camera.height, 3, std::vector<float>(63, 1.0f)},
                    io::SampleFormat::float32);
    result = test::run_command(camera.command("reconstruct"));
    CHECK(result.exit_code == 1);
    CHECK_THAT(result.output, Contains("rgb.exr: has 3 channels, expected 1"));
  }
  SECTION("a NaN pixel is refused, naming the file") {
    auto values = camera.sensor_frame(1);
    values[3] = std::numeric_limits<float>::quiet_NaN();
    io::write_image((in / "nan.exr").string(), io::Image{camera.width, camera.height, 1, values},
                    io::SampleFormat::float32);
    result = test::run_command(camera.command("reconstruct"));
    CHECK(result.exit_code == 1);
    CHECK_THAT(result.output, Contains("nan.exr: 1 NaN or infinite pixel(s), first at x=3, y=0"));
  }
  SECTION("--input writes beside the run's own outputs, never over them") {
    const auto own = sha256_file_hex((camera.artifacts / "reconstruct.h5").string());
    result = test::run_command(camera.command("reconstruct", "--input " + in.string()));
    INFO(result.output);
    CHECK(result.exit_code == 0);
    CHECK(sha256_file_hex((camera.artifacts / "reconstruct.h5").string()) == own);
    CHECK(std::filesystem::exists(camera.artifacts / "reconstruct-input/frames/reconstruct.h5"));
    CHECK(std::filesystem::exists(camera.artifacts /
                                  "reconstruct-input/frames/reconstruct/day/good.exr"));
    const auto elsewhere = camera.scratch / "elsewhere";
    result = test::run_command(camera.command(
        "reconstruct", "--input " + in.string() + " --output " + elsewhere.string()));
    CHECK(result.exit_code == 0);
    CHECK(std::filesystem::exists(elsewhere / "reconstruct.h5"));
    CHECK(test::run_command(camera.command("reconstruct", "--output " + elsewhere.string()))
              .exit_code == 2);
    // --output naming the run's own directory would replace its reconstruct.h5: refused.
    result = test::run_command(camera.command(
        "reconstruct", "--input " + in.string() + " --output " + camera.artifacts.string() + "/."));
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains("this run's own directory"));
    CHECK(sha256_file_hex((camera.artifacts / "reconstruct.h5").string()) == own);
    // Nor another run's directory, or a folder inside it (issue 37): refused, nothing written.
    const auto other = camera.scratch / "other-run";
    std::filesystem::create_directories(other / ".stamps");
    for (const auto& target : {other, other / "reconstruct"}) {
      result = test::run_command(
          camera.command("reconstruct", "--input " + in.string() + " --output " + target.string()));
      INFO(result.output);
      CHECK(result.exit_code == 2);
      CHECK_THAT(result.output, Contains("of another run"));
      CHECK_FALSE(std::filesystem::exists(other / "reconstruct.h5"));
      CHECK_FALSE(std::filesystem::exists(other / "reconstruct" / "reconstruct.h5"));
    }
  }
  SECTION("the input frames are dependencies by content") {
    const auto slices = [&] {
      return test::run_command(test::stage_binary("ura") + " --config " + camera.config.string() +
                               " --artifacts " + camera.artifacts.string() + " --print-slices")
          .output;
    };
    CHECK_THAT(slices(), !Contains("reconstruct\t~"));
    // The same frame rewritten with other values (same size): the stage is stale, naming it.
    auto values = camera.sensor_frame(1);
    io::write_image((in / "day/good.exr").string(),
                    io::Image{camera.width, camera.height, 1, values}, io::SampleFormat::float32);
    CHECK_THAT(slices(), Contains("reconstruct\t~changed: ") && Contains("day/good.exr"));
    // A frame added to the input folder, too.
    REQUIRE(test::run_command(camera.command("reconstruct")).exit_code == 0);
    CHECK_THAT(slices(), !Contains("reconstruct\t~"));
    io::write_image((in / "day/third.exr").string(), good, io::SampleFormat::float32);
    CHECK_THAT(slices(), Contains("reconstruct\t~files added or removed under"));
  }
  SECTION("a rerun with fewer frames leaves none of the earlier run's beside its own") {
    io::write_image((in / "day/second.exr").string(), good, io::SampleFormat::float32);
    REQUIRE(test::run_command(camera.command("reconstruct")).exit_code == 0);
    CHECK(std::filesystem::exists(camera.artifacts / "reconstruct/day/second.png"));
    std::filesystem::remove(in / "day/second.exr");
    REQUIRE(test::run_command(camera.command("reconstruct")).exit_code == 0);
    CHECK(std::filesystem::exists(camera.artifacts / "reconstruct/day/good.png"));
    CHECK_FALSE(std::filesystem::exists(camera.artifacts / "reconstruct/day/second.png"));
    CHECK_FALSE(std::filesystem::exists(camera.artifacts / "reconstruct/day/second.exr"));
    for (const auto& entry : std::filesystem::directory_iterator(camera.artifacts))
      CHECK_THAT(entry.path().filename().string(),
                 !Contains(".reconstruct.tmp-") && !Contains(".reconstruct.old-"));
  }
  SECTION("raw frames of the user's need the flat fields") {
    camera.write_config(fmt::format(R"("input": "{}", "input_kind": "raw")", in.string()));
    result = test::run_command(camera.command("reconstruct"));
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains("reconstruct.nuc_cold"));
  }
}
