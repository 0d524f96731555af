#include "common/io/miss_rate_plot.h"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "common/io/atomic_file.h"

namespace lwir::io {

void write_miss_rate_plot(const std::string& path, const std::string& title,
                          const std::vector<MissRateCurve>& curves) {
  static std::mutex plplot_mutex;  // PLplot keeps global state
  const std::lock_guard lock(plplot_mutex);
  AtomicFile atomic(path);
  plsdev("pngcairo");
  plsfnam(atomic.temporary_path().c_str());
  plsetopt("geometry", "900x700");
  plscolbg(255, 255, 255);
  plinit();
  plcol0(15);  // black on the white background
  plscol0(15, 0, 0, 0);
  plcol0(15);
  // x: FPPI 10^-2 .. 10^0; y: miss rate 0.01 .. 1, both log10.
  plenv(-2.0, 0.0, -2.0, 0.0, 0, 30);
  pllab("false positives per image", "miss rate", title.c_str());
  const int palette[][3] = {{220, 30, 30},  {30, 90, 220}, {20, 150, 60}, {200, 120, 0},
                            {140, 40, 170}, {0, 150, 160}, {90, 90, 90}};
  std::vector<PLINT> colours, line_styles;
  std::vector<const char*> labels;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto& rgb = palette[c % 7];
    plscol0(PLINT(1 + c % 7), rgb[0], rgb[1], rgb[2]);
    plcol0(PLINT(1 + c % 7));
    plwidth(2.0);
    std::vector<PLFLT> x, y;
    for (std::size_t k = 0; k < curves[c].fppi.size(); ++k) {
      if (curves[c].fppi[k] <= 0) continue;
      x.push_back(std::log10(curves[c].fppi[k]));
      y.push_back(std::log10(std::max(curves[c].miss_rate[k], 1e-3)));
    }
    if (!x.empty()) plline(PLINT(x.size()), x.data(), y.data());
    colours.push_back(PLINT(1 + c % 7));
    line_styles.push_back(1);
    labels.push_back(curves[c].label.c_str());
  }
  if (!curves.empty()) {
    const PLINT n = PLINT(curves.size());
    std::vector<PLINT> opt(std::size_t(n), PL_LEGEND_LINE), zeros(std::size_t(n), 0);
    std::vector<PLFLT> widths(std::size_t(n), 2.0), scales(std::size_t(n), 1.0);
    std::vector<const char*> symbols(std::size_t(n), "");
    PLFLT legend_width = 0, legend_height = 0;
    plcol0(15);
    pllegend(&legend_width, &legend_height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, 0, 0.02,
             0.02, 0.1, 0, 15, 1, 0, 0, n, opt.data(), 1.0, 1.0, 2.0, 1.0, colours.data(),
             labels.data(), colours.data(), zeros.data(), scales.data(), widths.data(),
             colours.data(), line_styles.data(), widths.data(), colours.data(), scales.data(),
             zeros.data(), symbols.data());
  }
  plend();
  atomic.commit();
}

}  // namespace lwir::io
