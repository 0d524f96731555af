#include "common/io/curve_plot.h"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "common/io/atomic_file.h"

namespace lwir::io {

namespace {

// One PNG page drawn by PLplot (which keeps global state: one page at a time in the process) on
// a white background, written atomically: the temporary is renamed into place by finish().
class PlplotPage {
 public:
  PlplotPage(const std::string& path, int width_px, int height_px, int columns, int rows)
      : lock_(mutex()), atomic_(path) {
    plsdev("pngcairo");
    plsfnam(atomic_.temporary_path().c_str());
    const std::string geometry = std::to_string(width_px) + "x" + std::to_string(height_px);
    plsetopt("geometry", geometry.c_str());
    plscolbg(255, 255, 255);
    plstar(columns, rows);
  }
  void finish() {
    plend();
    atomic_.commit();
  }

 private:
  static std::mutex& mutex() {
    static std::mutex plplot_mutex;
    return plplot_mutex;
  }
  std::lock_guard<std::mutex> lock_;
  AtomicFile atomic_;
};

}  // namespace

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
  const int rows = int((panels.size() + std::size_t(columns) - 1) / std::size_t(columns));
  PlplotPage page(path, width_px, height_px, columns, std::max(1, rows));
  const int palette[][3] = {{220, 30, 30},  {30, 90, 220}, {20, 150, 60}, {200, 120, 0},
                            {140, 40, 170}, {0, 150, 160}, {90, 90, 90},  {150, 80, 40}};
  for (const auto& panel : panels) {
    plscol0(15, 0, 0, 0);
    plcol0(15);
    const auto axis = [](double value, bool log) { return log ? std::log10(value) : value; };
    const PLINT axis_kind = (panel.log_x ? 10 : 0) + (panel.log_y ? 20 : 0);
    if (panel.legend_outside) {  // plenv's steps with a narrower viewport
      pladv(0);
      plschr(0, 0.85);                 // the narrower axes keep their tick labels apart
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
      // Past the palette the colours repeat (a panel of more curves tells them apart by style).
      const std::size_t slot =
          std::size_t(curve.colour >= 0 ? curve.colour : int(c)) % std::size(palette);
      const auto& rgb = palette[slot];
      plscol0(PLINT(1 + slot), rgb[0], rgb[1], rgb[2]);
      plcol0(PLINT(1 + slot));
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
      colours.push_back(PLINT(1 + slot));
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
  page.finish();
}

void write_image_grid(const std::string& path, const ImageGrid& grid, int cell_px) {
  const int columns = std::max<int>(1, int(grid.column_labels.size()));
  const int rows = std::max<int>(1, int(grid.row_labels.size()));
  const double aspect = double(grid.image_height) / std::max(1, grid.image_width);
  // Margins in pixels: row labels at the left, the title and column labels on top.
  const int left = 240, top = 80, gap = 6, cell_h = std::max(8, int(cell_px * aspect));
  const int width = left + columns * (cell_px + gap) + gap;
  const int height = top + rows * (cell_h + gap) + gap;
  PlplotPage page(path, width, height, 1, 1);
  pladv(0);
  plscol0(15, 0, 0, 0);
  plcol0(15);
  // Characters of a fixed height (PLplot's default grows with the page).
  plschr(3.0, 1.0);
  // The title across the top of the page.
  plvpor(0, 1, 0, 1);
  plwind(0, 1, 0, 1);
  plptex(0.5, 1.0 - 28.0 / height, 1, 0, 0.5, grid.title.c_str());
  // Colour map 1: a grey ramp from black (0) to white (1).
  plscmap1n(256);
  const PLFLT positions[2] = {0, 1}, grey[2] = {0, 1};
  plscmap1l(1, 2, positions, grey, grey, grey, nullptr);
  std::vector<PLFLT> column_major(std::size_t(grid.image_width) * grid.image_height);
  std::vector<PLFLT*> columns_of(std::size_t(grid.image_width));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      const std::size_t index = std::size_t(r) * columns + c;
      const double x0 = double(left + gap + c * (cell_px + gap)) / width;
      const double y1 = 1.0 - double(top + gap + r * (cell_h + gap)) / height;
      plvpor(x0, x0 + double(cell_px) / width, y1 - double(cell_h) / height, y1);
      plwind(0, grid.image_width, 0, grid.image_height);
      if (index < grid.images.size() && !grid.images[index].empty()) {
        const auto& image = grid.images[index];
        for (int x = 0; x < grid.image_width; ++x) {
          columns_of[std::size_t(x)] = column_major.data() + std::size_t(x) * grid.image_height;
          for (int y = 0; y < grid.image_height; ++y)  // PLplot's y runs upwards
            columns_of[std::size_t(x)][grid.image_height - 1 - y] =
                std::clamp(PLFLT(image[std::size_t(y) * grid.image_width + x]), PLFLT(0), PLFLT(1));
        }
        plimage(const_cast<const PLFLT* const*>(columns_of.data()), grid.image_width,
                grid.image_height, 0, grid.image_width, 0, grid.image_height, 0, 1, 0,
                grid.image_width, 0, grid.image_height);
      }
      plcol0(15);
      if (r == 0 && c < int(grid.column_labels.size()))
        plmtex("t", 0.8, 0.5, 0.5, grid.column_labels[std::size_t(c)].c_str());
      if (c == 0 && r < int(grid.row_labels.size()))
        plmtex("lv", 0.6, 0.5, 1.0, grid.row_labels[std::size_t(r)].c_str());
    }
  page.finish();
}

void write_curve_plot_grid(const std::string& path, const std::vector<CurvePlot>& panels) {
  const int columns = panels.size() > 3 ? 3 : std::max(1, int(panels.size()));
  const int rows = std::max(1, int((panels.size() + columns - 1) / columns));
  write_curve_plots(path, panels, columns, 620 * columns, 520 * rows);
}

}  // namespace lwir::io
