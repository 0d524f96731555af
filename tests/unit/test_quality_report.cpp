#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "common/recon/image_quality.h"
#include "common/recon/quality_report.h"
#include "common/ura/coded_aperture.h"

using namespace lwir;
using namespace lwir::recon;

TEST_CASE("PSNR and SSIM against closed forms", "[quality]") {
  const int w = 31, h = 21;
  std::vector<double> truth(w * h), shifted(w * h);
  for (int i = 0; i < w * h; ++i) truth[i] = 0.5 + 0.4 * std::sin(0.3 * i);
  for (int i = 0; i < w * h; ++i) shifted[i] = truth[i] + 0.1;
  // MSE = 0.01 -> 20 dB.
  CHECK(psnr_db(truth, shifted) == Approx(20.0));
  CHECK(std::isinf(psnr_db(truth, truth)));
  CHECK(ssim(truth, truth, w, h) == Approx(1.0));
  // A constant offset leaves the structure term at 1 and lowers only the luminance term
  // (2 mx my + c1) / (mx^2 + my^2 + c1) < 1.
  const double value = ssim(truth, shifted, w, h);
  CHECK(value < 1.0);
  CHECK(value > 0.9);
  // A constant image against a textured one has no structure in common.
  CHECK(ssim(truth, std::vector<double>(w * h, 0.5), w, h) < 0.1);
}

TEST_CASE("area resize keeps the mean and averages whole blocks", "[quality]") {
  std::vector<double> image(12 * 8);
  for (std::size_t i = 0; i < image.size(); ++i) image[i] = double(i % 7);
  const auto half = resize_area(image, 12, 8, 6, 4);
  CHECK(half[0] == Approx((image[0] + image[1] + image[12] + image[13]) / 4));
  const auto odd = resize_area(image, 12, 8, 5, 3);  // fractional footprints
  double mean_in = 0, mean_out = 0;
  for (double v : image) mean_in += v / double(image.size());
  for (double v : odd) mean_out += v / double(odd.size());
  CHECK(mean_out == Approx(mean_in).epsilon(1e-12));
}

TEST_CASE("on an ideal URA camera U^-1, U* = U^-1 and F* = U^-1 score alike", "[quality]") {
  const auto aperture = ura::singer_ura(25, 31, 21);
  const int w = 31, h = 21;
  const std::size_t n = std::size_t(w) * h;
  std::vector<float> f(n * n), inverse(n * n);
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px)
      for (int iy = 0; iy < h; ++iy)
        for (int ix = 0; ix < w; ++ix) {
          const std::size_t p = std::size_t(py) * w + px, i = std::size_t(iy) * w + ix;
          const std::size_t shift = std::size_t((py - iy + h) % h) * w + (px - ix + w) % w;
          f[p * n + i] = float(aperture.pattern[shift]);
          inverse[i * n + p] = float(aperture.decoder[shift]);
        }
  UstarModel model;
  model.width = w;
  model.height = h;
  model.decoder = aperture.decoder;
  model.alpha.assign(n, 1.0);
  model.beta.assign(n, 1.0);
  model.u.assign(n, 0.0);
  model.v.assign(n, 0.0);
  const auto report = quality_report(f, inverse, model, aperture, 1e-3, 1, "");
  REQUIRE(report.scenes.size() == 4);
  for (std::size_t t = 0; t < report.scenes.size(); ++t) {
    CHECK(report.ustar.psnr_db[t] == Approx(report.fstar.psnr_db[t]).epsilon(1e-4));
    CHECK(report.decoder.psnr_db[t] == Approx(report.fstar.psnr_db[t]).epsilon(1e-4));
    CHECK(report.fstar.psnr_db[t] > 40);  // 1e-3 noise through a well-conditioned decoder
  }
}

TEST_CASE("the KAIST sample joins the quality scenes when present", "[quality]") {
  const std::string root = std::string(LWIR_SOURCE_DIR) + "/../shared/kaist-sample";
  const auto scenes = quality_scenes(31, 21, root, 1);
  if (!std::filesystem::exists(root + "/images")) {
    CHECK(scenes.size() == 4);
    WARN("../shared/kaist-sample not present; KAIST frames not checked");
    return;
  }
  CHECK(scenes.size() > 4);
  for (std::size_t t = 4; t < scenes.size(); ++t) {
    CHECK(scenes[t].name.rfind("kaist ", 0) == 0);
    CHECK(scenes[t].truth.size() == 31u * 21u);
    const auto [low, high] = std::minmax_element(scenes[t].truth.begin(), scenes[t].truth.end());
    CHECK(*low >= 0.0);
    CHECK(*high <= 1.0);
    CHECK(*high > *low);  // real thermal content, not a blank frame
  }
}
