// CW-SSIM (Wang & Simoncelli 2005, common/recon/cw_ssim.h) and the misalignment study's lace
// target (common/recon/scenes.h).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "common/recon/cw_ssim.h"
#include "common/recon/image_quality.h"
#include "common/recon/scenes.h"

using lwir::recon::cw_ssim;

namespace {
// A lace-like thermal texture: smooth blobs and thin threads (the misalignment study's target).
std::vector<double> lace(int width, int height, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> image(std::size_t(width) * height, 0.5);
  for (int k = 0; k < 40; ++k) {
    const double cx = unit(random) * width, cy = unit(random) * height, r = 2 + 4 * unit(random);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        if (std::hypot(x - cx, y - cy) < r) image[std::size_t(y) * width + x] = 0.9;
  }
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if ((x + 2 * y) % 9 == 0) image[std::size_t(y) * width + x] = 0.2;
  return image;
}
std::vector<double> shifted(const std::vector<double>& image, int width, int height, int dx) {
  std::vector<double> result(image.size());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      result[std::size_t(y) * width + x] = image[std::size_t(y) * width + (x - dx + width) % width];
  return result;
}
}  // namespace

TEST_CASE("CW-SSIM: 1 for identical images, near 1 for small shifts, lower with noise",
          "[quality]") {
  const int w = 64, h = 48;
  const auto image = lace(w, h, 3);
  CHECK(cw_ssim(image, image, w, h) == Approx(1.0).margin(1e-12));
  const auto moved = shifted(image, w, h, 1);
  const double shift_cw = cw_ssim(image, moved, w, h);
  const double shift_ssim =
      lwir::recon::ssim(image, moved, w, h, lwir::recon::scene_dynamic_range(image));
  CHECK(shift_cw > 0.9);
  CHECK(shift_cw > shift_ssim + 0.2);  // SSIM punishes the shift, CW-SSIM hardly does
  std::mt19937 random(4);
  double previous = 1;
  for (double sigma : {0.02, 0.05, 0.1, 0.2}) {
    auto noisy = image;
    std::normal_distribution<double> noise(0, sigma);
    for (auto& value : noisy) value += noise(random);
    const double score = cw_ssim(image, noisy, w, h);
    CAPTURE(sigma, score);
    CHECK(score < previous);
    previous = score;
  }
  CHECK(previous < 0.8);  // 0.76 at sigma 0.2 (40 % of the contrast)
  // A different texture scores low.
  CHECK(cw_ssim(image, lace(w, h, 9), w, h) < 0.6);
}

TEST_CASE("the lace target: a net of cool threads on a hot background", "[quality]") {
  const auto lace = lwir::recon::lace_target(31, 21);
  int threads = 0;
  for (double value : lace) threads += value < 0.5;
  CHECK(threads > 31 * 21 / 5);      // a net, not a few dots
  CHECK(threads < 31 * 21 * 3 / 4);  // on a mostly hot background
}

TEST_CASE("CW-SSIM's window follows the grid", "[quality]") {
  CHECK(lwir::recon::cw_ssim_options_for(127, 91).window == 7);
  CHECK(lwir::recon::cw_ssim_options_for(31, 12).window == 4);
  CHECK(lwir::recon::cw_ssim_options_for(7, 3).window == 1);  // under 3: not scored
}
