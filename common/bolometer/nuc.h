#pragma once
// Two-point non-uniformity correction of raw bolometer frames (the standard flat-field method):
// from the per-pixel means m_cold, m_hot of two stacks of frames of a uniform blackbody at two
// temperatures, corrected = gain * raw + offset with
//   gain_p   = (hot_level - cold_level) / (m_hot_p - m_cold_p) / binning^2,
//   offset_p = cold_level / binning^2 - gain_p * m_cold_p,
// so that after binning a flat at either temperature reads cold_level / hot_level in every cell.
// Pixels whose response m_hot - m_cold is not finite or below `min_response_fraction` of the
// median are marked bad and replaced by the mean of their good 8-neighbours.
#include <cstdint>
#include <vector>

namespace lwir::bolometer {

struct TwoPointNuc {
  int width = 0, height = 0;
  double cold_level = 0, hot_level = 1;  // binned-cell units of the two flats
  std::vector<float> gain, offset;       // [height][width]
  std::vector<std::uint8_t> bad;         // 1 = bad pixel
  std::size_t bad_count() const;
};

// `cold`, `hot`: frames [count][height][width] (float), count >= 1 each.
TwoPointNuc compute_two_point_nuc(const std::vector<float>& cold, std::size_t cold_frames,
                                  const std::vector<float>& hot, std::size_t hot_frames, int width,
                                  int height, int binning, double cold_level, double hot_level,
                                  double min_response_fraction = 0.2);

// Corrects one raw frame [height][width] in place.
void apply_nuc(const TwoPointNuc& nuc, float* frame);

}  // namespace lwir::bolometer
