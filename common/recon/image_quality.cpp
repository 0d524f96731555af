#include "common/recon/image_quality.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/core/errors.h"
#include "common/recon/cw_ssim.h"

namespace lwir::recon {

double scene_dynamic_range(const std::vector<double>& truth) {
  if (truth.empty()) throw InternalError("dynamic range of an empty image");
  const auto [low, high] = std::minmax_element(truth.begin(), truth.end());
  return *high - *low;
}

double psnr_db(const std::vector<double>& truth, const std::vector<double>& estimate,
               double dynamic_range) {
  if (truth.size() != estimate.size() || truth.empty()) throw InternalError("psnr: sizes differ");
  if (!(dynamic_range > 0)) return std::nan("");
  double squared = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    squared += (truth[i] - estimate[i]) * (truth[i] - estimate[i]);
  const double mse = squared / double(truth.size());
  return mse > 0 ? 10 * std::log10(dynamic_range * dynamic_range / mse) : INFINITY;
}

double ssim(const std::vector<double>& x, const std::vector<double>& y, int width, int height,
            double dynamic_range) {
  if (x.size() != y.size() || x.size() != std::size_t(width) * std::size_t(height))
    throw InternalError("ssim: sizes differ");
  if (!(dynamic_range > 0)) return std::nan("");
  // 11 x 11 as Wang et al.; smaller (odd) windows for images smaller than that.
  int smallest = std::min({11, width, height});
  const int kWindow = smallest % 2 ? smallest : smallest - 1;
  constexpr double kSigma = 1.5, kK1 = 0.01, kK2 = 0.03;
  const double c1 = (kK1 * dynamic_range) * (kK1 * dynamic_range);
  const double c2 = (kK2 * dynamic_range) * (kK2 * dynamic_range);
  if (kWindow < 1) throw InternalError("ssim: empty image");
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

ImageScores score_image(const std::vector<double>& truth, const std::vector<double>& estimate,
                        int width, int height) {
  const double range = scene_dynamic_range(truth);
  ImageScores scores{psnr_db(truth, estimate, range), ssim(truth, estimate, width, height, range),
                     psnr_db(truth, estimate, 1.0), ssim(truth, estimate, width, height, 1.0)};
  const auto options = cw_ssim_options_for(width, height);
  if (options.window >= 3) scores.cw_ssim = cw_ssim(truth, estimate, width, height, options);
  return scores;
}

std::string score_text(double value) {
  return std::isnan(value) ? "-" : fmt::format("{:.3f}", value);
}

ImageScores mean_scores(const std::vector<ImageScores>& scores) {
  ImageScores mean;
  if (scores.empty()) return mean;
  mean.cw_ssim = 0;  // from "not scored" to a sum (NaN if any image is not scored)
  for (const auto& score : scores) {
    mean.psnr_range_db += score.psnr_range_db;
    mean.ssim_range += score.ssim_range;
    mean.psnr_peak1_db += score.psnr_peak1_db;
    mean.ssim_peak1 += score.ssim_peak1;
    mean.cw_ssim += score.cw_ssim;
  }
  const double count = double(scores.size());
  return {mean.psnr_range_db / count, mean.ssim_range / count, mean.psnr_peak1_db / count,
          mean.ssim_peak1 / count, mean.cw_ssim / count};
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
