#include "common/io/line_plot.h"

#include <algorithm>
#include <cmath>

#include "common/io/image_io.h"

namespace lwir::io {

void write_log_log_plot(const std::string& path, const std::vector<PlotSeries>& series,
                        double marker_x, int width, int height) {
  double x_low = INFINITY, x_high = -INFINITY, y_low = INFINITY, y_high = -INFINITY;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!(s.x[i] > 0 && s.y[i] > 0)) continue;
      x_low = std::min(x_low, std::log10(s.x[i]));
      x_high = std::max(x_high, std::log10(s.x[i]));
      y_low = std::min(y_low, std::log10(s.y[i]));
      y_high = std::max(y_high, std::log10(s.y[i]));
    }
  if (!(x_high > x_low)) x_high = x_low + 1;
  if (!(y_high > y_low)) y_high = y_low + 1;
  x_low = std::floor(x_low), x_high = std::ceil(x_high);
  y_low = std::floor(y_low), y_high = std::ceil(y_high);
  Image image{width, height, 3, std::vector<float>(std::size_t(width) * height * 3, 0.08f)};
  const int margin = 40;
  const auto to_pixel = [&](double lx, double ly) {
    return std::array<double, 2>{
        margin + (lx - x_low) / (x_high - x_low) * (width - 2 * margin),
        height - margin - (ly - y_low) / (y_high - y_low) * (height - 2 * margin)};
  };
  const auto put = [&](int x, int y, const std::array<float, 3>& colour) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    for (int c = 0; c < 3; ++c) image.at(y, x, c) = colour[c];
  };
  const auto line = [&](std::array<double, 2> a, std::array<double, 2> b,
                        const std::array<float, 3>& colour) {
    const int steps = static_cast<int>(std::max(std::abs(b[0] - a[0]), std::abs(b[1] - a[1]))) + 1;
    for (int k = 0; k <= steps; ++k) {
      const double t = double(k) / steps;
      put(int(std::lround(a[0] + t * (b[0] - a[0]))), int(std::lround(a[1] + t * (b[1] - a[1]))),
          colour);
    }
  };
  const std::array<float, 3> grey{0.5f, 0.5f, 0.5f};
  line(to_pixel(x_low, y_low), to_pixel(x_high, y_low), grey);
  line(to_pixel(x_low, y_low), to_pixel(x_low, y_high), grey);
  for (double d = x_low; d <= x_high; d += 1) {
    const auto p = to_pixel(d, y_low);
    line(p, {p[0], p[1] + 8}, grey);
  }
  for (double d = y_low; d <= y_high; d += 1) {
    const auto p = to_pixel(x_low, d);
    line(p, {p[0] - 8, p[1]}, grey);
  }
  if (marker_x > 0)
    line(to_pixel(std::log10(marker_x), y_low), to_pixel(std::log10(marker_x), y_high),
         {0.9f, 0.9f, 0.2f});
  for (const auto& s : series)
    for (std::size_t i = 1; i < s.x.size(); ++i)
      if (s.x[i - 1] > 0 && s.y[i - 1] > 0 && s.x[i] > 0 && s.y[i] > 0)
        line(to_pixel(std::log10(s.x[i - 1]), std::log10(s.y[i - 1])),
             to_pixel(std::log10(s.x[i]), std::log10(s.y[i])), s.colour);
  write_image(path, image, SampleFormat::uint8);
}

}  // namespace lwir::io
