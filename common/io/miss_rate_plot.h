#pragma once
// Miss rate against false positives per image on log axes, one curve per detector with its LAMR
// in the legend, in the style of the KAIST / Caltech benchmark figures; drawn with PLplot
// (pngcairo driver).
#include <string>
#include <vector>

namespace lwir::io {

struct MissRateCurve {
  std::string label;  // e.g. "7.58% MLPD"
  std::vector<double> fppi, miss_rate;
};

void write_miss_rate_plot(const std::string& path, const std::string& title,
                          const std::vector<MissRateCurve>& curves);

}  // namespace lwir::io
