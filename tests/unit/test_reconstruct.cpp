// reconstruct's building blocks: raw-frame binning and crop, the two-point NUC, frame sources and
// checks, and the round trip through an ideal URA camera.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "common/bolometer/nuc.h"
#include "common/bolometer/raw_frames.h"
#include "common/io/frame_source.h"
#include "common/io/hdf5_file.h"
#include "common/io/image_io.h"
#include "common/recon/reconstruct_config.h"
#include "common/recon/reconstructor.h"
#include "common/ura/coded_aperture.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;

namespace {
optics::GeometryConfig paper_bolometer() {
  optics::GeometryConfig geometry;  // 384 x 288 px, 17 um, 3 x 3 binning
  return geometry;
}
}  // namespace

TEST_CASE("the active area is centred on the bolometer and binned by sums", "[reconstruct]") {
  // Paper camera: 127 x 91 cells of 3 x 3 px = 381 x 273 px on 384 x 288.
  const auto paper = bolometer::raw_layout(paper_bolometer(), 127, 91);
  CHECK(paper.crop_x_px == 1);
  CHECK(paper.crop_y_px == 7);
  const auto layout = bolometer::raw_layout(paper_bolometer(), 31, 21);
  CHECK(layout.crop_x_px == (384 - 93) / 2);
  CHECK(layout.crop_y_px == (288 - 63) / 2);
  // Each raw pixel of cell c holds c + 1 plus its position within the cell / 100; outside the
  // active area a huge value that must not leak in.
  std::vector<float> raw(layout.raw_size(), 1e6f), cells(layout.cell_count());
  for (int y = 0; y < layout.raw_height; ++y)
    for (int x = 0; x < layout.raw_width; ++x)
      if (layout.in_active_area(x, y))
        raw[std::size_t(y) * layout.raw_width + x] =
            float(layout.cell_of(x, y) + 1) + float((x - layout.crop_x_px) % 3) / 100.0f;
  bolometer::bin_active_area(layout, raw.data(), cells.data());
  for (std::size_t c = 0; c < cells.size(); ++c)
    REQUIRE(cells[c] == Approx(9.0 * double(c + 1) + 3 * (0.00 + 0.01 + 0.02)).epsilon(1e-6));
  // Cell (0, 0) starts at the crop offset.
  CHECK(layout.cell_of(layout.crop_x_px, layout.crop_y_px) == 0);
  CHECK(layout.cell_of(layout.crop_x_px + 3, layout.crop_y_px + 3) == 32);
  CHECK_FALSE(layout.in_active_area(layout.crop_x_px - 1, layout.crop_y_px));
  CHECK_THROWS_WITH(bolometer::raw_layout(paper_bolometer(), 129, 91),
                    Contains("exceeds the 384x288"));
}

TEST_CASE("the two-point NUC removes a known gain and offset pattern exactly", "[reconstruct]") {
  const int width = 24, height = 18, binning = 3;
  const std::size_t size = std::size_t(width) * height;
  std::mt19937 random(3);
  std::normal_distribution<double> normal(0, 1);
  std::vector<double> gain(size), offset(size);
  for (std::size_t p = 0; p < size; ++p) {
    gain[p] = 1 + 0.1 * normal(random);
    offset[p] = 5000 + 300 * normal(random);
  }
  gain[50] = 0;  // a dead pixel
  const double counts = 100, cold = 10, hot = 100;
  // Raw counts for a given per-cell level map (cell levels / 9 per pixel).
  const auto expose = [&](const std::vector<double>& pixel_irradiance) {
    std::vector<float> raw(size);
    for (std::size_t p = 0; p < size; ++p)
      raw[p] = float(offset[p] + gain[p] * counts * pixel_irradiance[p]);
    return raw;
  };
  const auto flat = [&](double level, int frames) {
    std::vector<float> stack;
    for (int k = 0; k < frames; ++k) {
      const auto frame = expose(std::vector<double>(size, level / 9));
      stack.insert(stack.end(), frame.begin(), frame.end());
    }
    return stack;
  };
  const auto nuc = bolometer::compute_two_point_nuc(flat(cold, 2), 2, flat(hot, 3), 3, width,
                                                    height, binning, cold, hot);
  REQUIRE(nuc.bad_count() == 1);
  CHECK(nuc.bad[50] == 1);
  // A scene that is uniform around the dead pixel (so its repair is exact) and varies elsewhere.
  std::vector<double> irradiance(size);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      irradiance[std::size_t(y) * width + x] = (y < 6 ? 4.0 : 1.0 + 0.3 * x + 0.2 * y) / 9;
  auto frame = expose(irradiance);
  bolometer::apply_nuc(nuc, frame.data());
  for (std::size_t p = 0; p < size; ++p)
    REQUIRE(double(frame[p]) == Approx(irradiance[p]).epsilon(1e-4));
  // Swapped stacks are refused.
  CHECK_THROWS_WITH(bolometer::compute_two_point_nuc(flat(hot, 1), 1, flat(cold, 1), 1, width,
                                                     height, binning, cold, hot),
                    Contains("swapped"));
}

TEST_CASE("reconstruct(simulate(x)) = x on a noiseless ideal URA camera", "[reconstruct]") {
  const auto aperture = ura::singer_ura(25, 31, 21);
  const int w = aperture.width, h = aperture.height;
  const std::size_t n = std::size_t(w) * h;
  std::mt19937 random(5);
  std::uniform_real_distribution<float> unit(0, 1);
  const int frames = 5;
  std::vector<float> scenes(frames * n), sensors(frames * n), result(frames * n);
  for (auto& value : scenes) value = unit(random);
  // y_p = sum_i pattern[p - i] x_i (cyclic, 2-D): the ideal camera, computed directly.
  for (int f = 0; f < frames; ++f)
    for (int py = 0; py < h; ++py)
      for (int px = 0; px < w; ++px) {
        double sum = 0;
        for (int iy = 0; iy < h; ++iy)
          for (int ix = 0; ix < w; ++ix)
            sum += aperture.pattern[std::size_t((py - iy + h) % h) * w + (px - ix + w) % w] *
                   scenes[f * n + std::size_t(iy) * w + ix];
        sensors[f * n + std::size_t(py) * w + px] = float(sum);
      }
  const auto decoder = recon::Reconstructor::decoder(aperture, 1.0, 8);
  decoder.apply(sensors.data(), result.data(), frames);
  for (std::size_t k = 0; k < result.size(); ++k)
    REQUIRE(result[k] == Approx(scenes[k]).margin(2e-5));
  // The dense path with F* = U^-1 gives the same.
  std::vector<float> inverse(n * n);
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix)
      for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px)
          inverse[(std::size_t(iy) * w + ix) * n + std::size_t(py) * w + px] =
              float(aperture.decoder[std::size_t((py - iy + h) % h) * w + (px - ix + w) % w]);
  const auto dense = recon::Reconstructor::dense(inverse, n, 8);
  std::fill(result.begin(), result.end(), 0.0f);
  dense.apply(sensors.data(), result.data(), frames);
  for (std::size_t k = 0; k < result.size(); ++k)
    REQUIRE(result[k] == Approx(scenes[k]).margin(2e-5));
}

TEST_CASE("frame sources: directories, globs, stacks and their errors", "[reconstruct]") {
  test::ScratchDirectory scratch("frames");
  const io::Image image{4, 3, 1, std::vector<float>(12, 0.5f)};
  std::filesystem::create_directories(scratch / "in/day");
  io::write_image((scratch / "in/day/b.exr").string(), image, io::SampleFormat::float32);
  io::write_image((scratch / "in/a.exr").string(), image, io::SampleFormat::float32);
  test::write_text(scratch / "in/notes.txt", "not a frame");
  auto directory = io::resolve_frame_source((scratch / "in").string(), "/sensor");
  CHECK(directory.names == std::vector<std::string>{"a", "day/b"});
  auto glob = io::resolve_frame_source((scratch / "in/*.exr").string(), "/sensor");
  CHECK(glob.names == std::vector<std::string>{"a"});
  {
    auto file = io::Hdf5File::create((scratch / "stack.h5").string());
    file.write("/frames", std::vector<float>(2 * 12, 1.0f), {2, 3, 4});
  }
  auto stack_source = io::resolve_frame_source((scratch / "stack.h5").string() + ":/frames", "/x");
  const auto stack = io::read_stack(stack_source);
  CHECK(stack.count == 2);
  CHECK(stack.width == 4);
  CHECK(stack_source.names == std::vector<std::string>{"frame_00000", "frame_00001"});
  auto missing_dataset = io::resolve_frame_source((scratch / "stack.h5").string(), "/sensor");
  CHECK_THROWS_WITH(io::read_stack(missing_dataset), Contains("no dataset /sensor"));
  CHECK_THROWS_WITH(io::resolve_frame_source((scratch / "nothing").string(), "/x"),
                    Contains("no such file or directory"));
  CHECK_THROWS_WITH(io::resolve_frame_source((scratch / "in/*.png").string(), "/x"),
                    Contains("no image frames"));
}

TEST_CASE("frame checks name NaN and saturated pixels", "[reconstruct]") {
  std::vector<float> frame(12, 100.0f);
  CHECK(recon::frame_problem(frame.data(), 4, 3, 0).empty());
  frame[6] = 65535;
  CHECK(recon::frame_problem(frame.data(), 4, 3, 0).empty());
  CHECK_THAT(recon::frame_problem(frame.data(), 4, 3, 65535),
             Contains("1 saturated pixel") && Contains("x=2, y=1"));
  frame[1] = std::numeric_limits<float>::quiet_NaN();
  CHECK_THAT(recon::frame_problem(frame.data(), 4, 3, 65535),
             Contains("1 NaN or infinite") && Contains("x=1, y=0"));
}
