#include "common/io/curve_plot.h"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "common/io/atomic_file.h"

namespace lwir::io {

CurvePlot mtf_curve_axes(std::string title) {
  CurvePlot axes;
  axes.title = std::move(title);
  axes.x_label = "cycles per cell";
  axes.y_label = "MTF";
  axes.x_max = 0.5;
  axes.y_max = 1.1;
  axes.legend_text_scale = 0.6;
  axes.legend_outside = true;
  return axes;
}

void write_curve_plots(const std::string& path, const std::vector<CurvePlot>& panels, int columns,
                       int width_px, int height_px) {
  static std::mutex plplot_mutex;  // PLplot keeps global state
  const std::lock_guard lock(plplot_mutex);
  AtomicFile atomic(path);
  const int rows = int((panels.size() + std::size_t(columns) - 1) / std::size_t(columns));
  plsdev("pngcairo");
  plsfnam(atomic.temporary_path().c_str());
  const std::string geometry = std::to_string(width_px) + "x" + std::to_string(height_px);
  plsetopt("geometry", geometry.c_str());
  plscolbg(255, 255, 255);
  plstar(columns, std::max(1, rows));
  const int palette[][3] = {{220, 30, 30},  {30, 90, 220}, {20, 150, 60}, {200, 120, 0},
                            {140, 40, 170}, {0, 150, 160}, {90, 90, 90}};
  for (const auto& panel : panels) {
    plscol0(15, 0, 0, 0);
    plcol0(15);
    const auto axis = [](double value, bool log) { return log ? std::log10(value) : value; };
    const PLINT axis_kind = (panel.log_x ? 10 : 0) + (panel.log_y ? 20 : 0);
    if (panel.legend_outside) {  // plenv's steps with a narrower viewport
      pladv(0);
      plschr(0, 0.85);  // the narrower axes keep their tick labels apart
      plvpor(0.19, 0.62, 0.20, 0.88);  // room for the y label and the x label below
      plwind(axis(panel.x_min, panel.log_x), axis(panel.x_max, panel.log_x),
             axis(panel.y_min, panel.log_y), axis(panel.y_max, panel.log_y));
      plbox(panel.log_x ? "bcnstl" : "bcnst", 0, 0, panel.log_y ? "bcnstvl" : "bcnstv", 0, 0);
    } else {
      plschr(0, 1.0);
      plenv(axis(panel.x_min, panel.log_x), axis(panel.x_max, panel.log_x),
            axis(panel.y_min, panel.log_y), axis(panel.y_max, panel.log_y), 0, axis_kind);
    }
    pllab(panel.x_label.c_str(), panel.y_label.c_str(), panel.title.c_str());
    std::vector<PLINT> colours, styles;
    std::vector<const char*> labels;
    for (std::size_t c = 0; c < panel.curves.size(); ++c) {
      const auto& curve = panel.curves[c];
      const auto& rgb = palette[c % 7];
      plscol0(PLINT(1 + c % 7), rgb[0], rgb[1], rgb[2]);
      plcol0(PLINT(1 + c % 7));
      plwidth(2.0);
      pllsty(curve.dashed ? 2 : 1);
      std::vector<PLFLT> x, y;
      for (std::size_t k = 0; k < curve.x.size(); ++k) {
        if ((panel.log_x && curve.x[k] <= 0) || (panel.log_y && curve.y[k] <= 0)) continue;
        x.push_back(axis(curve.x[k], panel.log_x));
        y.push_back(axis(std::clamp(curve.y[k], panel.y_min, panel.y_max), panel.log_y));
      }
      if (!x.empty()) plline(PLINT(x.size()), x.data(), y.data());
      pllsty(1);
      colours.push_back(PLINT(1 + c % 7));
      styles.push_back(curve.dashed ? 2 : 1);
      labels.push_back(curve.label.c_str());
    }
    if (!panel.curves.empty()) {
      const PLINT count = PLINT(panel.curves.size());
      const std::size_t size = std::size_t(count);
      std::vector<PLINT> options(size, PL_LEGEND_LINE), zeros(size, 0);
      std::vector<PLFLT> widths(size, 2.0), scales(size, 1.0);
      std::vector<const char*> symbols(size, "");
      PLFLT legend_width = 0, legend_height = 0;
      plcol0(15);
      const PLINT position = panel.legend_outside ? PL_POSITION_OUTSIDE | PL_POSITION_RIGHT : 0;
      pllegend(&legend_width, &legend_height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
               position, 0.02, 0.0, 0.05, 0, 15, 1, 0, 0, count, options.data(), 1.0,
               panel.legend_text_scale, panel.legend_text_scale < 1 ? 1.6 : 2.0, 1.0,
               colours.data(), labels.data(), colours.data(), zeros.data(), scales.data(),
               widths.data(), colours.data(), styles.data(), widths.data(), colours.data(),
               scales.data(), zeros.data(), symbols.data());
    }
  }
  plend();
  atomic.commit();
}

void write_curve_plot_grid(const std::string& path, const std::vector<CurvePlot>& panels) {
  const int columns = panels.size() > 3 ? 3 : std::max(1, int(panels.size()));
  const int rows = std::max(1, int((panels.size() + columns - 1) / columns));
  write_curve_plots(path, panels, columns, 620 * columns, 520 * rows);
}

}  // namespace lwir::io
