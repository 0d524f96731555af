#include "common/analysis/slanted_edge_mtf.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "common/core/errors.h"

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
    throw InternalError("slanted_edge_mtf: image too small or of the wrong size");
  const double pi = std::numbers::pi;
  // 1. Per-row centroid of the derivative |d/dx| (central difference) under a Hamming window
  //    centred on a first estimate, as sfrmat3 does to suppress noise far from the edge.
  std::vector<double> derivatives(image.size(), 0.0);
  for (int y = 0; y < height; ++y)
    for (int x = 1; x + 1 < width; ++x)
      derivatives[std::size_t(y) * width + x] =
          0.5 * (image[std::size_t(y) * width + x + 1] - image[std::size_t(y) * width + x - 1]);
  auto windowed_centroid = [&](int y, double centre) {
    double sum = 0, moment = 0;
    for (int x = 0; x < width; ++x) {
      const double offset = (x - centre) / width;
      const double window = std::abs(offset) < 0.5 ? 0.54 + 0.46 * std::cos(2 * pi * offset) : 0.0;
      sum += window * derivatives[std::size_t(y) * width + x];
      moment += window * x * derivatives[std::size_t(y) * width + x];
    }
    if (std::abs(sum) < 1e-12) throw NoEdgeFound("slanted_edge_mtf: a row has no edge");
    return moment / sum;
  };
  // 2. Least-squares line x = a + b y through the centroids.
  auto fit_line = [&](const std::vector<double>& centroids) {
    double sy = 0, sx = 0, syy = 0, sxy = 0;
    const double count = double(height);
    for (int y = 0; y < height; ++y) {
      sy += y;
      sx += centroids[std::size_t(y)];
      syy += double(y) * y;
      sxy += y * centroids[std::size_t(y)];
    }
    const double b = (count * sxy - sy * sx) / (count * syy - sy * sy);
    return std::pair<double, double>{(sx - b * sy) / count, b};
  };
  std::vector<double> centroids(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    double sum = 0, moment = 0;
    for (int x = 0; x < width; ++x) {
      sum += derivatives[std::size_t(y) * width + x];
      moment += x * derivatives[std::size_t(y) * width + x];
    }
    if (std::abs(sum) < 1e-12) throw NoEdgeFound("slanted_edge_mtf: a row has no edge");
    centroids[std::size_t(y)] = windowed_centroid(y, moment / sum);
  }
  auto [intercept, slope] = fit_line(centroids);
  // Second pass (sfrmat3): each row's window centred on the fitted line instead of the row's own
  // estimate, so that a row pulled away by noise or an artefact cannot move its own window.
  for (int y = 0; y < height; ++y)
    centroids[std::size_t(y)] = windowed_centroid(y, intercept + slope * y);
  std::tie(intercept, slope) = fit_line(centroids);
  MtfCurve curve;
  curve.edge_angle_deg = std::atan(slope) * 180 / pi;
  if (std::abs(curve.edge_angle_deg) < 1 || std::abs(curve.edge_angle_deg) > 45)
    throw NoEdgeFound("slanted_edge_mtf: the edge must be 1 to 45 degrees off the grid");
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
  // 4. LSF by central differences, windowed around its peak.
  std::vector<double> lsf(std::size_t(length), 0.0);
  for (int k = 1; k + 1 < length; ++k)
    lsf[std::size_t(k)] =
        0.5 * (esf[std::size_t(first_bin + k + 1)] - esf[std::size_t(first_bin + k - 1)]);
  std::size_t peak = 0;
  for (std::size_t k = 0; k < lsf.size(); ++k)
    if (std::abs(lsf[k]) > std::abs(lsf[peak])) peak = k;
  // A Tukey window (flat over the central half, cosine tapers outside) rather than sfrmat3's
  // Hamming: on the small patches of a lensless reconstruction (+-6 cells) the Hamming window
  // cuts the LSF's tails and raises MTF50 by ~7 % for a 1.2-pixel Gaussian blur.
  const double half = std::max(double(peak), double(length - 1) - double(peak)) + 1;
  for (std::size_t k = 0; k < lsf.size(); ++k) {
    const double offset = std::abs(double(k) - double(peak)) / half;  // 0 .. 1
    if (offset > 0.5) lsf[k] *= 0.5 * (1 + std::cos(pi * (offset - 0.5) / 0.5));
  }
  // 5. |DFT| to 1 cycle/pixel, normalised at 0, with the derivative's response
  //    sin(2 pi f d) / (2 pi f d) (d = 1/4 pixel) divided out.
  //    The LSF is zero-padded to 8x the ESF's full bin count: a denser sampling of the same
  //    transform (MTF50 interpolates between close frequencies even on small patches), on a
  //    frequency grid fixed by the patch width, so that curves of the same patch size average.
  const double spacing = 1.0 / factor;
  const int points = 8 * bins;
  for (int k = 0; k <= points / 4; ++k) {
    const double frequency = double(k) / (points * spacing);  // cycles per pixel
    if (frequency > 1.0 + 1e-12) break;
    std::complex<double> sum = 0;
    for (int j = 0; j < length; ++j)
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
