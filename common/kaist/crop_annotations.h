#pragma once
// KAIST annotations carried into a crop that is resized to the lensless camera's r x s grid
// (paper section 5.2, docs/kaist-synth.md): boxes are clipped to the crop and scaled; a box with
// less than `min_inside_fraction` of its area inside becomes an ignore region, one entirely
// outside is dropped; `cyclist`, `people` and `person?` are ignore regions; a `person` more than
// `occluded_fraction` occluded becomes `occluded_person` (occlusion from the visible-part box when
// annotated, else occlusion level 2 stands for it).
#include <vector>

#include "common/kaist/bbgt.h"

namespace lwir::kaist {

struct CropRegion {
  double left = 0, top = 0, width = 0, height = 0;  // source pixels, 0-based continuous
};

struct CropLabelRules {
  double min_inside_fraction = 0.5;
  double occluded_fraction = 0.6;
};

// Fraction of the box hidden, from the visible-part box (nullopt-like -1 when not annotated).
double occluded_fraction(const BbgtObject& object);
// Whether the object is a regular (non-ignore) label after the rules: person or occluded_person.
bool is_regular(const BbgtObject& object);

// bbGt coordinates are 1-based pixel indices (left edge of pixel 1 at 0); so are the results.
// Objects outside the crop, or under half a crop pixel high or wide, are dropped.
std::vector<BbgtObject> map_to_crop(const std::vector<BbgtObject>& objects, const CropRegion& crop,
                                    int out_width, int out_height, const CropLabelRules& rules);

}  // namespace lwir::kaist
