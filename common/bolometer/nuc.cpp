#include "common/bolometer/nuc.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "common/core/errors.h"

namespace lwir::bolometer {

std::size_t TwoPointNuc::bad_count() const {
  return std::size_t(std::count(bad.begin(), bad.end(), std::uint8_t(1)));
}

namespace {
std::vector<double> mean_frame(const std::vector<float>& frames, std::size_t count,
                               std::size_t size) {
  if (count == 0 || frames.size() != count * size)
    throw InternalError("NUC: a flat-field stack has the wrong size or no frames");
  std::vector<double> mean(size, 0.0);
  for (std::size_t f = 0; f < count; ++f)
    for (std::size_t p = 0; p < size; ++p) mean[p] += frames[f * size + p];
  for (auto& value : mean) value /= double(count);
  return mean;
}
}  // namespace

TwoPointNuc compute_two_point_nuc(const std::vector<float>& cold, std::size_t cold_frames,
                                  const std::vector<float>& hot, std::size_t hot_frames, int width,
                                  int height, int binning, double cold_level, double hot_level,
                                  double min_response_fraction) {
  const std::size_t size = std::size_t(width) * height;
  const auto m_cold = mean_frame(cold, cold_frames, size);
  const auto m_hot = mean_frame(hot, hot_frames, size);
  TwoPointNuc nuc;
  nuc.width = width;
  nuc.height = height;
  nuc.cold_level = cold_level;
  nuc.hot_level = hot_level;
  nuc.gain.assign(size, 0.0f);
  nuc.offset.assign(size, 0.0f);
  nuc.bad.assign(size, 0);
  std::vector<double> response(size);
  for (std::size_t p = 0; p < size; ++p) response[p] = m_hot[p] - m_cold[p];
  std::vector<double> sorted;
  for (double value : response)
    if (std::isfinite(value)) sorted.push_back(value);
  if (sorted.empty()) throw RuntimeError("NUC: no pixel has a finite flat-field response");
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2),
                   sorted.end());
  const double median = sorted[sorted.size() / 2];
  if (!(median > 0))
    throw RuntimeError(
        "NUC: the hot flat field is not brighter than the cold one (median response <= 0); are "
        "the two stacks swapped?");
  const double per_pixel = 1.0 / (double(binning) * binning);
  for (std::size_t p = 0; p < size; ++p) {
    if (!std::isfinite(response[p]) || response[p] < min_response_fraction * median) {
      nuc.bad[p] = 1;
      continue;
    }
    const double gain = (hot_level - cold_level) * per_pixel / response[p];
    nuc.gain[p] = float(gain);
    nuc.offset[p] = float(cold_level * per_pixel - gain * m_cold[p]);
  }
  return nuc;
}

void apply_nuc(const TwoPointNuc& nuc, float* frame) {
  const std::size_t size = std::size_t(nuc.width) * nuc.height;
  for (std::size_t p = 0; p < size; ++p) frame[p] = nuc.gain[p] * frame[p] + nuc.offset[p];
  if (nuc.bad_count() == 0) return;
  // Bad pixels: mean of the good 8-neighbours (0 when there is none).
  std::vector<float> repaired(frame, frame + size);
  for (int y = 0; y < nuc.height; ++y)
    for (int x = 0; x < nuc.width; ++x) {
      const std::size_t p = std::size_t(y) * nuc.width + x;
      if (!nuc.bad[p]) continue;
      double sum = 0;
      int count = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= nuc.width || ny >= nuc.height) continue;
          const std::size_t q = std::size_t(ny) * nuc.width + nx;
          if (nuc.bad[q]) continue;
          sum += frame[q];
          ++count;
        }
      repaired[p] = count ? float(sum / count) : 0.0f;
    }
  std::copy(repaired.begin(), repaired.end(), frame);
}

}  // namespace lwir::bolometer
