#pragma once
// A minimal log-log line plot rendered to an RGB image (no text: axes with decade ticks; the
// caption belongs in the docs), for sweeps and convergence curves.
#include <array>
#include <string>
#include <vector>

namespace lwir::io {

struct PlotSeries {
  std::vector<double> x, y;  // positive values
  std::array<float, 3> colour{1, 1, 1};
};

// Writes a PNG of the series on shared log axes; `marker_x` > 0 draws a vertical line there.
void write_log_log_plot(const std::string& path, const std::vector<PlotSeries>& series,
                        double marker_x = 0, int width = 800, int height = 500);

}  // namespace lwir::io
