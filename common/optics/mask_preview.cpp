#include "common/optics/mask_preview.h"

#include <algorithm>
#include <cmath>

#include "common/io/image_io.h"

namespace lwir::optics {

void write_mask_overview_png(const std::string& path, const MaskDesign& design, int max_width_px) {
  const int factor = std::max(1, (design.width_px + max_width_px - 1) / max_width_px);
  io::Image image{design.width_px / factor, design.height_px / factor, 1, {}};
  image.pixels.assign(std::size_t(image.width) * image.height, 0.0f);
  for (int y = 0; y < image.height * factor; ++y)
    for (int x = 0; x < image.width * factor; ++x)
      image.at(y / factor, x / factor) += design.transmission[std::size_t(y) * design.width_px + x];
  // Area average, brightened so that sparse plates stay visible: sqrt of the open fraction.
  for (auto& value : image.pixels) value = std::sqrt(value / float(factor * factor));
  io::write_image(path, image, io::SampleFormat::uint8);
}

void write_mask_zoom_png(const std::string& path, const MaskDesign& design, int window_px) {
  if (design.elements.empty()) return;
  const auto radius = [](const MaskElement& e) { return std::hypot(e.centre_x_um, e.centre_y_um); };
  const auto [centre, corner] = std::minmax_element(
      design.elements.begin(), design.elements.end(),
      [&](const MaskElement& a, const MaskElement& b) { return radius(a) < radius(b); });
  const int window = std::min({window_px, design.width_px, design.height_px});
  const int gap = std::max(4, window / 50);
  io::Image image{2 * window + gap, window, 1, {}};
  image.pixels.assign(std::size_t(image.width) * image.height, 0.5f);  // grey gap
  int panel = 0;
  for (const MaskElement* element : {&*centre, &*corner}) {
    const int cx = static_cast<int>(element->centre_x_um / design.pitch_um + 0.5 * design.width_px);
    const int cy =
        static_cast<int>(element->centre_y_um / design.pitch_um + 0.5 * design.height_px);
    const int x0 = std::clamp(cx - window / 2, 0, design.width_px - window);
    const int y0 = std::clamp(cy - window / 2, 0, design.height_px - window);
    for (int y = 0; y < window; ++y)
      for (int x = 0; x < window; ++x)
        image.at(y, panel * (window + gap) + x) =
            design.transmission[std::size_t(y0 + y) * design.width_px + x0 + x];
    ++panel;
  }
  io::write_image(path, image, io::SampleFormat::uint8);
}

}  // namespace lwir::optics
