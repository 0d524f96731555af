#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/recon/cw_ssim.h"
#include "common/recon/image_quality.h"
#include "common/recon/quality_report.h"
#include "common/recon/scenes.h"
#include "common/ura/coded_aperture.h"
#include "test_helpers.h"

using namespace lwir;
using namespace lwir::recon;

namespace {

// A textured scene of range `range` above `floor`, and the truth plus a constant `offset`.
std::vector<double> sine_scene(int w, int h, double floor, double range) {
  std::vector<double> scene(std::size_t(w) * h);
  for (int i = 0; i < w * h; ++i) scene[i] = floor + range * (0.5 + 0.5 * std::sin(0.3 * i));
  return scene;
}

std::vector<double> plus(std::vector<double> image, double offset) {
  for (auto& value : image) value += offset;
  return image;
}

}  // namespace

TEST_CASE("PSNR and SSIM against closed forms", "[quality]") {
  const int w = 31, h = 21;
  const auto truth = sine_scene(w, h, 0.1, 0.8);
  const double range = scene_dynamic_range(truth);
  CHECK(range == Approx(0.8).margin(1e-3));  // the sine reaches within 1e-3 of its extremes
  const auto shifted = plus(truth, 0.1);
  // MSE = 0.01: 20 dB with peak 1, 20 + 20 log10(L) against the scene's range L.
  CHECK(psnr_db(truth, shifted, 1.0) == Approx(20.0));
  CHECK(psnr_db(truth, shifted, range) == Approx(20.0 + 20 * std::log10(range)));
  CHECK(std::isinf(psnr_db(truth, truth, range)));
  CHECK(ssim(truth, truth, w, h, range) == Approx(1.0));
  // A constant offset leaves the structure term at 1 and lowers only the luminance term
  // (2 mx my + c1) / (mx^2 + my^2 + c1) < 1.
  const double value = ssim(truth, shifted, w, h, range);
  CHECK(value < 1.0);
  CHECK(value > 0.9);
  // A constant image against a textured one has no structure in common.
  CHECK(ssim(truth, std::vector<double>(w * h, 0.5), w, h, range) < 0.1);
  // A constant truth has no range: its range-based scores are NaN, not a number that looks fine.
  const std::vector<double> flat(w * h, 0.3);
  CHECK(std::isnan(psnr_db(flat, shifted, scene_dynamic_range(flat))));
  CHECK(std::isnan(score_image(flat, shifted, w, h).ssim_range));
}

TEST_CASE("each image's CW-SSIM is the misalignment study's measure against the truth",
          "[quality]") {
  const int w = 31, h = 21;
  const auto truth = lace_target(w, h);
  CHECK(score_image(truth, truth, w, h).cw_ssim == Approx(1.0).margin(1e-12));
  // The lace moved by one cell (cyclically): CW-SSIM forgives the shift that SSIM punishes.
  std::vector<double> moved(truth.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      moved[std::size_t(y) * w + x] = truth[std::size_t(y) * w + (x + w - 1) % w];
  const auto scores = score_image(truth, moved, w, h);
  CHECK(scores.cw_ssim == Approx(cw_ssim(truth, moved, w, h, {3, 4, 7, 1e-6})).epsilon(1e-12));
  CHECK(scores.cw_ssim > scores.ssim_range + 0.2);
  // The window is a third of the shorter side on small grids; under 9 cells there is none.
  const auto small = sine_scene(9, 9, 0.1, 0.8);
  CHECK(score_image(small, plus(small, 0.05), 9, 9).cw_ssim ==
        Approx(cw_ssim(small, plus(small, 0.05), 9, 9, {3, 4, 3, 1e-6})).epsilon(1e-12));
  const auto tiny = sine_scene(8, 9, 0.1, 0.8);
  CHECK(std::isnan(score_image(tiny, tiny, 8, 9).cw_ssim));
  CHECK(mean_scores({scores, score_image(truth, truth, w, h)}).cw_ssim ==
        Approx((scores.cw_ssim + 1.0) / 2));
}

TEST_CASE("scores against the scene's range do not reward a dark scene", "[quality]") {
  const int w = 31, h = 21;
  // The same scene and the same relative error at full range and at a fifth of it (as the darker
  // KAIST frames are): the range-based scores are equal, the peak-1 ones are inflated.
  const auto bright = sine_scene(w, h, 0.0, 1.0), dark = sine_scene(w, h, 0.0, 0.2);
  auto bright_estimate = bright, dark_estimate = dark;
  for (int i = 0; i < w * h; ++i) {
    const double error = 0.2 * std::cos(0.7 * i + 0.2 * (i / w));
    bright_estimate[i] += error;
    dark_estimate[i] += 0.2 * error;
  }
  const auto at_full = score_image(bright, bright_estimate, w, h);
  const auto at_fifth = score_image(dark, dark_estimate, w, h);
  CHECK(at_fifth.psnr_range_db == Approx(at_full.psnr_range_db).epsilon(1e-9));
  CHECK(at_fifth.ssim_range == Approx(at_full.ssim_range).epsilon(1e-9));
  // Peak 1: 20 log10(5) = 13.98 dB better for the same relative error, and a higher SSIM.
  CHECK(at_fifth.psnr_peak1_db - at_full.psnr_peak1_db == Approx(20 * std::log10(5.0)));
  INFO("SSIM at full range " << at_full.ssim_peak1 << ", at a fifth " << at_fifth.ssim_peak1);
  CHECK(at_fifth.ssim_peak1 > at_full.ssim_peak1 + 0.005);
  // At full range [0, 1] both definitions agree.
  CHECK(at_full.psnr_range_db == Approx(at_full.psnr_peak1_db).margin(0.01));
  const auto mean = mean_scores({at_full, at_fifth});
  CHECK(mean.psnr_peak1_db == Approx((at_full.psnr_peak1_db + at_fifth.psnr_peak1_db) / 2));
}

TEST_CASE("PSNR and SSIM agree with scikit-image's", "[quality]") {
  // The independent implementation: scikit-image's peak_signal_noise_ratio and
  // structural_similarity (gaussian_weights, sigma 1.5, population covariances), Debian's
  // python3-skimage, which `make test`'s set-up installs.
  const std::string python = "/usr/bin/python3";
  if (test::run_command(python + " -c 'import skimage.metrics'").exit_code != 0) {
    LWIR_SKIP("no scikit-image for " << python << " (Debian package python3-skimage)");
    return;
  }
  test::ScratchDirectory scratch("skimage");
  const int w = 40, h = 27;
  struct Case {
    const char* name;
    std::vector<double> truth, estimate;
  };
  std::vector<Case> cases;
  for (const double range : {1.0, 0.35}) {
    const auto truth = sine_scene(w, h, 0.05, range);
    auto estimate = truth;
    for (int i = 0; i < w * h; ++i)
      estimate[i] += 0.04 * range * std::sin(1.7 * i) + 0.02 * std::cos(0.11 * i);
    cases.push_back({range == 1.0 ? "full range" : "dark", truth, estimate});
  }
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::ofstream out(scratch / ("case" + std::to_string(c) + ".txt"));
    out.precision(17);
    for (std::size_t i = 0; i < cases[c].truth.size(); ++i)
      out << cases[c].truth[i] << ' ' << cases[c].estimate[i] << '\n';
  }
  const std::string script = fmt::format(
      "import numpy as np\n"
      "from skimage.metrics import peak_signal_noise_ratio, structural_similarity\n"
      "for c in range({count}):\n"
      "    t, e = np.loadtxt('{dir}/case%d.txt' % c, unpack=True)\n"
      "    t = t.reshape({h}, {w}); e = e.reshape({h}, {w})\n"
      "    for L in (t.max() - t.min(), 1.0):\n"
      "        p = peak_signal_noise_ratio(t, e, data_range=L)\n"
      "        s = structural_similarity(t, e, data_range=L, gaussian_weights=True, sigma=1.5,\n"
      "                                  use_sample_covariance=False)\n"
      "        print('%.12f %.12f' % (p, s))\n",
      fmt::arg("count", cases.size()), fmt::arg("dir", scratch.path().string()), fmt::arg("w", w),
      fmt::arg("h", h));
  test::write_text(scratch / "score.py", script);
  const auto result = test::run_command(python + " " + (scratch / "score.py").string());
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  std::istringstream lines(result.output);
  for (const auto& entry : cases) {
    INFO(entry.name);
    const auto ours = score_image(entry.truth, entry.estimate, w, h);
    double psnr_range = 0, ssim_range = 0, psnr_peak1 = 0, ssim_peak1 = 0;
    REQUIRE(lines >> psnr_range >> ssim_range >> psnr_peak1 >> ssim_peak1);
    CHECK(ours.psnr_range_db == Approx(psnr_range).epsilon(1e-10));
    CHECK(ours.ssim_range == Approx(ssim_range).epsilon(1e-9));
    CHECK(ours.psnr_peak1_db == Approx(psnr_peak1).epsilon(1e-10));
    CHECK(ours.ssim_peak1 == Approx(ssim_peak1).epsilon(1e-9));
  }
  // The two definitions differ on the dark case (the point of issue 24).
  const auto dark = score_image(cases[1].truth, cases[1].estimate, w, h);
  CHECK(dark.psnr_peak1_db - dark.psnr_range_db > 8);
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
    const auto& fstar = report.fstar.scores[t];
    CHECK(report.ustar.scores[t].psnr_range_db == Approx(fstar.psnr_range_db).epsilon(1e-4));
    CHECK(report.decoder.scores[t].psnr_range_db == Approx(fstar.psnr_range_db).epsilon(1e-4));
    CHECK(report.ustar.scores[t].ssim_range == Approx(fstar.ssim_range).epsilon(1e-4));
    CHECK(fstar.psnr_peak1_db > 40);  // 1e-3 noise through a well-conditioned decoder
    // Peak 1 and range differ by 20 log10(L) (scenes in [0, 1]: L <= 1).
    const double range = scene_dynamic_range(report.scenes[t].truth);
    CHECK(fstar.psnr_peak1_db - fstar.psnr_range_db == Approx(-20 * std::log10(range)));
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
