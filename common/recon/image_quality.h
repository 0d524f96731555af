#pragma once
// Image-quality measures for reconstructions of [height][width] images with values in [0, 1]:
// PSNR and SSIM (Wang et al. 2004: 11 x 11 Gaussian window, sigma 1.5, K1 = 0.01, K2 = 0.03,
// dynamic range 1, mean over the window positions that fit; a smaller odd window for images under
// 11 pixels), and an area-averaging resize.
#include <vector>

namespace lwir::recon {

double psnr_db(const std::vector<double>& truth, const std::vector<double>& estimate);
double ssim(const std::vector<double>& truth, const std::vector<double>& estimate, int width,
            int height);
// Resizes by exact area averaging (each output pixel is the mean of the input area it covers):
// the anti-aliasing filter for downsampling.
std::vector<double> resize_area(const std::vector<double>& image, int width, int height,
                                int out_width, int out_height);

}  // namespace lwir::recon
