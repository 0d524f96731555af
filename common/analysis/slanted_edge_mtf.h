#pragma once
// The ISO 12233 slanted-edge MTF (as sfrmat3): per-row edge centroids of the derivative, a
// least-squares line through them, the edge-spread function supersampled in 1/4-pixel bins of
// the distance to that line, its derivative (the line-spread function) under a Tukey window
// centred on its peak (flat over its central half), |DFT| normalised to 1 at zero frequency, and
// the correction of the central-difference derivative's own response. Near-vertical edges (rows
// cross the edge); transpose the image for near-horizontal ones.
#include <vector>

#include "common/core/errors.h"

namespace lwir::analysis {

// The image holds no measurable edge (a row without one, or an edge too close to or too far from
// vertical): a property of the data, which a study records as "no edge".
class NoEdgeFound : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

struct MtfCurve {
  std::vector<double> frequency;  // cycles per pixel, 0 .. 1 (the 4x supersampled ESF reaches 2)
  std::vector<double> mtf;
  double edge_angle_deg = 0;  // of the fitted edge from the vertical
  double mtf50 = 0;           // cycles per pixel where the MTF first falls to 0.5 (0 if never)
};

// `image` [height][width]; throws NoEdgeFound when no edge is found in a row or the edge is too
// close to vertical to supersample (|angle| < 1 degree) or too far (> 45 degrees).
MtfCurve slanted_edge_mtf(const std::vector<double>& image, int width, int height);

// First frequency where `mtf` falls to `level`, linearly interpolated; 0 if it never does.
double mtf_crossing(const std::vector<double>& frequency, const std::vector<double>& mtf,
                    double level);

}  // namespace lwir::analysis
