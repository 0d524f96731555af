#include "common/analysis/slanted_edge_mtf.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace lwir::analysis {

double mtf_crossing(const std::vector<double>& frequency, const std::vector<double>& mtf,
                    double level) {
  for (std::size_t k = 1; k < mtf.size(); ++k)
    if (mtf[k] <= level && mtf[k - 1] > level)
      return frequency[k - 1] +
             (frequency[k] - frequency[k - 1]) * (mtf[k - 1] - level) / (mtf[k - 1] - mtf[k]);
  return 0;
}

MtfCurve slanted_edge_mtf(const std::vector<double>& image, int width, int height) {
  if (image.size() != std::size_t(width) * height || width < 8 || height < 8)
    throw std::invalid_argument("slanted_edge_mtf: image too small or of the wrong size");
  const double pi = std::numbers::pi;
  // 1. Per-row centroid of the derivative |d/dx| (central difference) under a Hamming window
  //    centred on the row's first-pass centroid, as sfrmat3 does to suppress noise far away.
  std::vector<double> rows, centroids;
  for (int y = 0; y < height; ++y) {
    const double* row = image.data() + std::size_t(y) * width;
    std::vector<double> derivative(std::size_t(width), 0.0);
    for (int x = 1; x + 1 < width; ++x)
      derivative[std::size_t(x)] = 0.5 * (row[x + 1] - row[x - 1]);
    double sum = 0, moment = 0;
    for (int x = 0; x < width; ++x) {
      sum += derivative[std::size_t(x)];
      moment += x * derivative[std::size_t(x)];
    }
    if (std::abs(sum) < 1e-12) throw std::invalid_argument("slanted_edge_mtf: a row has no edge");
    const double first = moment / sum;
    sum = moment = 0;
    for (int x = 0; x < width; ++x) {
      const double offset = (x - first) / width;
      const double window = std::abs(offset) < 0.5 ? 0.54 + 0.46 * std::cos(2 * pi * offset) : 0.0;
      sum += window * derivative[std::size_t(x)];
      moment += window * x * derivative[std::size_t(x)];
    }
    rows.push_back(y);
    centroids.push_back(moment / sum);
  }
  // 2. Least-squares line x = a + b y.
  double sy = 0, sx = 0, syy = 0, sxy = 0;
  const double count = double(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    sy += rows[k];
    sx += centroids[k];
    syy += rows[k] * rows[k];
    sxy += rows[k] * centroids[k];
  }
  const double slope = (count * sxy - sy * sx) / (count * syy - sy * sy);
  const double intercept = (sx - slope * sy) / count;
  MtfCurve curve;
  curve.edge_angle_deg = std::atan(slope) * 180 / pi;
  if (std::abs(curve.edge_angle_deg) < 1 || std::abs(curve.edge_angle_deg) > 45)
    throw std::invalid_argument("slanted_edge_mtf: the edge must be 1 to 45 degrees off the grid");
  // 3. ESF in 1/4-pixel bins of the horizontal distance to the line (sfrmat3 bins along x).
  constexpr int factor = 4;
  const int bins = factor * width;
  std::vector<double> esf_sum(std::size_t(bins), 0.0), esf_count(std::size_t(bins), 0.0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double distance = x - (intercept + slope * y);  // pixels
      const int bin = int(std::floor(distance * factor)) + bins / 2;
      if (bin < 0 || bin >= bins) continue;
      esf_sum[std::size_t(bin)] += image[std::size_t(y) * width + x];
      esf_count[std::size_t(bin)] += 1;
    }
  std::vector<double> esf(static_cast<std::size_t>(bins), 0.0);
  int first_bin = -1, last_bin = -1;
  for (int k = 0; k < bins; ++k)
    if (esf_count[std::size_t(k)] > 0) {
      esf[std::size_t(k)] = esf_sum[std::size_t(k)] / esf_count[std::size_t(k)];
      if (first_bin < 0) first_bin = k;
      last_bin = k;
    }
  // Empty bins (rare at these angles) take the neighbour's value.
  for (int k = first_bin + 1; k <= last_bin; ++k)
    if (esf_count[std::size_t(k)] == 0) esf[std::size_t(k)] = esf[std::size_t(k - 1)];
  const int length = last_bin - first_bin + 1;
  // 4. LSF by central differences, Hamming window centred on its peak.
  std::vector<double> lsf(std::size_t(length), 0.0);
  for (int k = 1; k + 1 < length; ++k)
    lsf[std::size_t(k)] =
        0.5 * (esf[std::size_t(first_bin + k + 1)] - esf[std::size_t(first_bin + k - 1)]);
  std::size_t peak = 0;
  for (std::size_t k = 0; k < lsf.size(); ++k)
    if (std::abs(lsf[k]) > std::abs(lsf[peak])) peak = k;
  const double half = std::max(double(peak), double(length - 1) - double(peak)) + 1;
  for (std::size_t k = 0; k < lsf.size(); ++k) {
    const double offset = (double(k) - double(peak)) / (2 * half);
    lsf[k] *= 0.54 + 0.46 * std::cos(2 * pi * offset);
  }
  // 5. |DFT| to 1 cycle/pixel, normalised at 0, with the derivative's response
  //    sin(2 pi f d) / (2 pi f d) (d = 1/4 pixel) divided out.
  const double spacing = 1.0 / factor;
  const int points = length;
  for (int k = 0; k <= points / 4; ++k) {
    const double frequency = double(k) / (points * spacing);  // cycles per pixel
    if (frequency > 1.0 + 1e-12) break;
    std::complex<double> sum = 0;
    for (int j = 0; j < points; ++j)
      sum += lsf[std::size_t(j)] * std::polar(1.0, -2 * pi * k * j / double(points));
    curve.frequency.push_back(frequency);
    curve.mtf.push_back(std::abs(sum));
  }
  const double dc = curve.mtf.front();
  for (std::size_t k = 0; k < curve.mtf.size(); ++k) {
    const double argument = 2 * pi * curve.frequency[k] * spacing;
    const double correction = k == 0 ? 1.0 : std::sin(argument) / argument;
    curve.mtf[k] /= dc * correction;
  }
  curve.mtf50 = mtf_crossing(curve.frequency, curve.mtf, 0.5);
  return curve;
}

}  // namespace lwir::analysis
