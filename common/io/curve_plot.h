#pragma once
// The one plotter: curves with axes, labels and a legend, and labelled image grids, drawn with
// PLplot (pngcairo driver) on a white page: the miss-rate / FPPI figures of kaist-eval (log-log),
// the MTF curves of the studies, the mu sweep and the fit's convergence, the contact sheets.
#include <string>
#include <vector>

namespace lwir::io {

struct Curve {
  std::string label;
  std::vector<double> x, y;
  bool dashed = false;
  int colour = -1;  // index into the 8-colour palette; -1: by the curve's position
};

struct CurvePlot {
  std::string title, x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;  // data units (log plots: positive)
  bool log_x = false, log_y = false;
  double legend_text_scale = 1.0;  // smaller for panels with many curves
  bool legend_outside = false;     // right of the axes (the axes take 50 % of the panel's width)
  std::vector<Curve> curves;
};

// A grid of grey images with a title, a label above each column and left of each row (contact
// sheets: scenes by method; reconstructed edges: directions by angle), on a white page.
struct ImageGrid {
  std::string title;
  std::vector<std::string> column_labels, row_labels;
  int image_width = 0, image_height = 0;   // pixels of each image
  std::vector<std::vector<float>> images;  // [row * columns + column][y][x], shown 0 .. 1
};
void write_image_grid(const std::string& path, const ImageGrid& grid, int cell_px = 160);

// Axes for MTF curves (the mtf stage and the design study): cycles per cell 0 to 0.5 (Nyquist),
// MTF 0 to 1.1, a small legend right of the axes for the many angles.
CurvePlot mtf_curve_axes(std::string title);

// The panels three a row (fewer when there are fewer), 620 x 520 px each: the studies' figures.
void write_curve_plot_grid(const std::string& path, const std::vector<CurvePlot>& panels);

// One panel per plot, laid out in `columns` columns.
void write_curve_plots(const std::string& path, const std::vector<CurvePlot>& panels,
                       int columns = 1, int width_px = 900, int height_px = 700);

}  // namespace lwir::io
