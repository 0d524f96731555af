#include "common/kaist/crop_annotations.h"

#include <algorithm>
#include <cmath>

namespace lwir::kaist {

double occluded_fraction(const BbgtObject& object) {
  if (!object.has_visible_box() || object.box.area() <= 0) return -1;
  return 1.0 - intersection(object.visible, object.box).area() / object.box.area();
}

bool is_regular(const BbgtObject& object) {
  return object.ignore == 0 && (object.label == "person" || object.label == "occluded_person");
}

std::vector<BbgtObject> map_to_crop(const std::vector<BbgtObject>& objects, const CropRegion& crop,
                                    int out_width, int out_height, const CropLabelRules& rules) {
  const Box region{crop.left, crop.top, crop.width, crop.height};
  const double sx = out_width / crop.width, sy = out_height / crop.height;
  // 1-based pixel box -> continuous 0-based, clip, scale into the crop, back to 1-based.
  const auto map_box = [&](const Box& box) {
    const Box continuous{box.left - 1, box.top - 1, box.width, box.height};
    const Box clipped = intersection(continuous, region);
    return Box{(clipped.left - crop.left) * sx + 1, (clipped.top - crop.top) * sy + 1,
               clipped.width * sx, clipped.height * sy};
  };
  std::vector<BbgtObject> mapped;
  for (const auto& object : objects) {
    const Box continuous{object.box.left - 1, object.box.top - 1, object.box.width,
                         object.box.height};
    const double area = continuous.area();
    const double inside = area > 0 ? intersection(continuous, region).area() / area : 0.0;
    if (inside <= 0) continue;
    BbgtObject result = object;
    if (object.label == "person") {
      const double hidden = occluded_fraction(object);
      const bool occluded = hidden >= 0 ? hidden > rules.occluded_fraction : object.occlusion >= 2;
      if (occluded) result.label = "occluded_person";
    } else {
      result.ignore = 1;  // cyclist, people, person?, anything else
    }
    if (inside < rules.min_inside_fraction) result.ignore = 1;
    result.box = map_box(object.box);
    // bbGt files hold whole pixels: a box under half a pixel high or wide in the crop would be
    // written with no area (and COCO would keep it as a zero-area ignore region): drop it.
    if (std::lround(result.box.width) < 1 || std::lround(result.box.height) < 1) continue;
    result.visible = object.has_visible_box() ? map_box(object.visible) : Box{};
    if (result.visible.area() <= 0) result.visible = Box{};
    mapped.push_back(result);
  }
  return mapped;
}

}  // namespace lwir::kaist
