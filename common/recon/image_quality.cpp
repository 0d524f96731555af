#include "common/recon/image_quality.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lwir::recon {

double psnr_db(const std::vector<double>& truth, const std::vector<double>& estimate) {
  if (truth.size() != estimate.size() || truth.empty())
    throw std::invalid_argument("psnr: sizes differ");
  double squared = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    squared += (truth[i] - estimate[i]) * (truth[i] - estimate[i]);
  const double mse = squared / double(truth.size());
  return mse > 0 ? 10 * std::log10(1.0 / mse) : INFINITY;
}

double ssim(const std::vector<double>& x, const std::vector<double>& y, int width, int height) {
  // 11 x 11 as Wang et al.; smaller (odd) windows for images smaller than that.
  int smallest = std::min({11, width, height});
  const int kWindow = smallest % 2 ? smallest : smallest - 1;
  constexpr double kSigma = 1.5, c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  if (kWindow < 1) throw std::invalid_argument("ssim: empty image");
  std::vector<std::vector<double>> weights(kWindow, std::vector<double>(kWindow));
  double total = 0;
  for (int j = 0; j < kWindow; ++j)
    for (int i = 0; i < kWindow; ++i) {
      const double dx = i - kWindow / 2, dy = j - kWindow / 2;
      weights[j][i] = std::exp(-(dx * dx + dy * dy) / (2 * kSigma * kSigma));
      total += weights[j][i];
    }
  double sum = 0;
  int count = 0;
  for (int y0 = 0; y0 + kWindow <= height; ++y0)
    for (int x0 = 0; x0 + kWindow <= width; ++x0) {
      double mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0;
      for (int j = 0; j < kWindow; ++j)
        for (int i = 0; i < kWindow; ++i) {
          const double w = weights[j][i] / total;
          const std::size_t k = std::size_t(y0 + j) * width + (x0 + i);
          mx += w * x[k];
          my += w * y[k];
          sxx += w * x[k] * x[k];
          syy += w * y[k] * y[k];
          sxy += w * x[k] * y[k];
        }
      sxx -= mx * mx;
      syy -= my * my;
      sxy -= mx * my;
      sum += ((2 * mx * my + c1) * (2 * sxy + c2)) / ((mx * mx + my * my + c1) * (sxx + syy + c2));
      ++count;
    }
  return sum / count;
}

std::vector<double> resize_area(const std::vector<double>& image, int width, int height,
                                int out_width, int out_height) {
  std::vector<double> out(std::size_t(out_width) * out_height, 0.0);
  const double sx = double(width) / out_width, sy = double(height) / out_height;
  for (int oy = 0; oy < out_height; ++oy) {
    const double y_low = oy * sy, y_high = (oy + 1) * sy;
    for (int ox = 0; ox < out_width; ++ox) {
      const double x_low = ox * sx, x_high = (ox + 1) * sx;
      double sum = 0, area = 0;
      for (int y = int(y_low); y < std::min(height, int(std::ceil(y_high))); ++y) {
        const double wy = std::min(y_high, y + 1.0) - std::max(y_low, double(y));
        for (int x = int(x_low); x < std::min(width, int(std::ceil(x_high))); ++x) {
          const double wx = std::min(x_high, x + 1.0) - std::max(x_low, double(x));
          sum += wx * wy * image[std::size_t(y) * width + x];
          area += wx * wy;
        }
      }
      out[std::size_t(oy) * out_width + ox] = area > 0 ? sum / area : 0.0;
    }
  }
  return out;
}

}  // namespace lwir::recon
