#pragma once
// The KAIST / Caltech pedestrian evaluation (Dollar et al.'s MATLAB toolbox, bbGt evalRes and
// compRoc, with the KAIST benchmark's settings; ../shared/kaist-eval/README.md): per-image greedy
// matching of score-sorted detections to regular boxes by IoU >= 0.5 (preferred) or to ignore
// regions by intersection over detection area >= 0.5; pooled miss rate against false positives
// per image; the log-average miss rate over nine FPPI points 10^-2 .. 10^0.
#include <map>
#include <string>
#include <vector>

#include "common/kaist/bbgt.h"
#include "common/kaist/kaist_layout.h"

namespace lwir::kaist {

// One evaluation setting: which boxes are regular (height range, occlusion levels, day/night).
struct EvalSetting {
  std::string name;
  double min_height = 1, max_height = 1e30;  // inclusive
  std::vector<int> occlusion_levels = {0, 1, 2};
  enum class Time { all, day, night } time = Time::all;
};
// The nine settings: reasonable-all/day/night, near, medium, far, none, partial, heavy.
// Heights scale with `height_scale` (1 for 640 x 512 frames; r/640-ish for the lensless crops).
std::vector<EvalSetting> standard_settings(double height_scale = 1);

// The image border: boxes reaching within `margin` of it become ignore regions
// (x < 5, y < 5, x + w > 635, y + h > 507 for 640 x 512).
struct EvalImage {
  int width = 640, height = 512;
  double margin = 5;
};

struct Detection {
  Box box;
  double score = 0;
};

// Ground truth of one image as the evaluation sees it for a setting.
struct GroundTruthBox {
  Box box;
  bool ignore = false;
};
std::vector<GroundTruthBox> evaluation_boxes(const std::vector<BbgtObject>& objects,
                                             const EvalSetting& setting, const EvalImage& image);

// Per-image matching result: for each detection (in the order given), 1 = true positive,
// 0 = false positive, -1 = matched an ignore region (left out of the curve).
std::vector<int> match_detections(const std::vector<GroundTruthBox>& truth,
                                  const std::vector<Detection>& detections, double threshold = 0.5);

struct Curve {
  std::vector<double> fppi, miss_rate;       // one point per (non-ignored) detection, by score
  std::vector<double> reference_miss_rates;  // at 10^-2, 10^-1.75, ..., 10^0
  double lamr = 1;                           // log-average miss rate (fraction)
  double final_recall = 0;                   // recall at the last detection
  std::size_t images = 0, regular_boxes = 0;
};

struct FrameTruth {
  FrameId id;
  std::vector<BbgtObject> objects;
};

// Evaluates detections [frame index] against the frames for one setting (frames outside the
// setting's time of day are left out, as their images do not count).
Curve evaluate(const std::vector<FrameTruth>& frames,
               const std::vector<std::vector<Detection>>& detections, const EvalSetting& setting,
               const EvalImage& image);

// Detections from an aggregated file `image_id,x,y,w,h,score` (image_id 1-based in frame-list
// order); throws RuntimeError "path:line: what" for malformed lines.
std::vector<std::vector<Detection>> read_aggregated_detections(const std::string& path,
                                                               std::size_t frames);
// Detections from per-image files `label x1 y1 x2 y2 score` in `directory`, named after each
// frame (setXX_VYYY_IZZZZZ.txt or setXX/VYYY/IZZZZZ.txt); missing files mean no detections.
std::vector<std::vector<Detection>> read_per_image_detections(
    const std::string& directory, const std::vector<FrameTruth>& frames);
// Detections from a COCO results JSON [{image_id, bbox [x, y, w, h], score}] with image ids
// mapped through `image_ids` (COCO id -> frame index); bbox is 0-based and becomes 1-based.
std::vector<std::vector<Detection>> read_coco_detections(
    const std::string& path, const std::map<long, std::size_t>& image_ids, std::size_t frames);

// Ground truth for evaluate(): the frames, and for COCO input the image ids and image size.
struct EvalGroundTruth {
  std::vector<FrameTruth> frames;
  std::map<long, std::size_t> coco_ids;  // COCO image id -> frame index
  int width = 640, height = 512;
  bool coco = false;
};

// The lensless dataset's COCO ground truth (kaist-synth coco/*.json) back into per-image bbGt
// objects; frames in image order, day/night from each image's "frame" key.
EvalGroundTruth read_coco_ground_truth(const std::string& path);

// Ground truth: a frame list and an annotation directory (nested or flat file names).
std::vector<FrameTruth> read_ground_truth(const std::string& annotation_dir,
                                          const std::vector<FrameId>& frames);

}  // namespace lwir::kaist
