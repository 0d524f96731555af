#pragma once
// Image-quality measures for reconstructions of [height][width] images, scored against the truth
// with a dynamic range L (issue 24):
//   PSNR = 10 log10(L^2 / MSE);
//   SSIM of Wang et al. 2004: 11 x 11 Gaussian window, sigma 1.5, K1 = 0.01, K2 = 0.03,
//   c1 = (K1 L)^2, c2 = (K2 L)^2, population (not sample) covariances, the mean over the window
//   positions that fit (a smaller odd window for images under 11 pixels). With L = data_range
//   these are scikit-image's peak_signal_noise_ratio and structural_similarity(gaussian_weights=
//   True, sigma=1.5, use_sample_covariance=False), which tests/unit/test_quality_report.cpp checks.
// The tables' definition is L = the scene's own range, max - min of the truth (as LenslessPiCam's
// benchmark and scikit-image's data_range): it does not reward a dark scene for its darkness.
// The peak-1 figures (L = 1 on scenes in [0, 1], the project's tables before issue 24) are kept
// beside them. CW-SSIM (Wang & Simoncelli 2005, recon/cw_ssim.h: the measure of the paper's
// Fig. 9-10 and of the misalignment study) is scored against the truth too: it forgives the
// small shifts of a misaligned decoder that SSIM punishes, and needs no dynamic range. Also an
// area-averaging resize.
#include <limits>
#include <string>
#include <vector>

namespace lwir::recon {

// max - min of the truth: the dynamic range L of the tables. 0 for a constant image, whose
// range-based scores are then NaN (no range to compare against).
double scene_dynamic_range(const std::vector<double>& truth);

double psnr_db(const std::vector<double>& truth, const std::vector<double>& estimate,
               double dynamic_range);
double ssim(const std::vector<double>& truth, const std::vector<double>& estimate, int width,
            int height, double dynamic_range);

// One reconstruction's scores under both definitions.
struct ImageScores {
  double psnr_range_db = 0, ssim_range = 0;  // L = the scene's range (the tables' definition)
  double psnr_peak1_db = 0, ssim_peak1 = 0;  // L = 1
  // cw_ssim_options_for the grid; NaN ("not scored") on a side under 9 cells, or when read from
  // an artifact written before it was scored.
  double cw_ssim = std::numeric_limits<double>::quiet_NaN();
};
ImageScores score_image(const std::vector<double>& truth, const std::vector<double>& estimate,
                        int width, int height);
// A score as the tables print it: 3 decimals, "-" when not scored (NaN).
std::string score_text(double value);

// The mean of each score.
ImageScores mean_scores(const std::vector<ImageScores>& scores);

// Resizes by exact area averaging (each output pixel is the mean of the input area it covers):
// the anti-aliasing filter for downsampling.
std::vector<double> resize_area(const std::vector<double>& image, int width, int height,
                                int out_width, int out_height);

}  // namespace lwir::recon
