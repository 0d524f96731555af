#include "common/kaist/evaluation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "common/core/errors.h"

namespace lwir::kaist {

namespace fs = std::filesystem;

std::vector<EvalSetting> standard_settings(double s) {
  using Time = EvalSetting::Time;
  return {
      {"reasonable-all", 55 * s, 1e30, {0, 1}, Time::all},
      {"reasonable-day", 55 * s, 1e30, {0, 1}, Time::day},
      {"reasonable-night", 55 * s, 1e30, {0, 1}, Time::night},
      {"near", 115 * s, 1e30, {0}, Time::all},
      {"medium", 45 * s, 115 * s, {0}, Time::all},
      {"far", 1 * s, 45 * s, {0}, Time::all},
      {"occlusion-none", 1 * s, 1e30, {0}, Time::all},
      {"occlusion-partial", 1 * s, 1e30, {1}, Time::all},
      {"occlusion-heavy", 1 * s, 1e30, {2}, Time::all},
  };
}

std::vector<GroundTruthBox> evaluation_boxes(const std::vector<BbgtObject>& objects,
                                             const EvalSetting& setting, const EvalImage& image) {
  std::vector<GroundTruthBox> boxes;
  for (const auto& object : objects) {
    const bool regular_label = object.label == "person" || object.label == "occluded_person";
    const bool ignore_label =
        object.label == "people" || object.label == "person?" || object.label == "cyclist";
    if (!regular_label && !ignore_label) continue;  // bbLoad keeps only lbls and ilbls
    const Box& b = object.box;
    const bool occlusion_ok =
        std::find(setting.occlusion_levels.begin(), setting.occlusion_levels.end(),
                  object.occlusion) != setting.occlusion_levels.end();
    const bool ignore = ignore_label || object.ignore != 0 || b.height < setting.min_height ||
                        b.height > setting.max_height || !occlusion_ok || b.left < image.margin ||
                        b.top < image.margin || b.right() > image.width - image.margin ||
                        b.bottom() > image.height - image.margin;
    boxes.push_back({b, ignore});
  }
  // Regular boxes first (bbGt evalRes sorts the ignore flag ascending, stably).
  std::stable_sort(
      boxes.begin(), boxes.end(),
      [](const GroundTruthBox& a, const GroundTruthBox& b) { return !a.ignore && b.ignore; });
  return boxes;
}

std::vector<int> match_detections(const std::vector<GroundTruthBox>& truth,
                                  const std::vector<Detection>& detections, double threshold) {
  std::vector<int> labels(detections.size(), 0);
  std::vector<char> matched(truth.size(), 0);
  // Detections by descending score (stable), as evalRes does.
  std::vector<std::size_t> order(detections.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return detections[a].score > detections[b].score;
  });
  for (std::size_t d : order) {
    const Box& det = detections[d].box;
    double best = threshold;
    int best_index = -1;
    for (std::size_t g = 0; g < truth.size(); ++g) {
      if (matched[g]) continue;
      // Once a regular box matched, ignore regions (sorted last) are not considered.
      if (best_index >= 0 && !truth[std::size_t(best_index)].ignore && truth[g].ignore) break;
      const double inter = intersection(det, truth[g].box).area();
      const double overlap =
          truth[g].ignore ? inter / det.area() : inter / (det.area() + truth[g].box.area() - inter);
      if (overlap < best) continue;
      best = overlap;
      best_index = int(g);
    }
    if (best_index < 0) {
      labels[d] = 0;
    } else if (truth[std::size_t(best_index)].ignore) {
      labels[d] = -1;
    } else {
      matched[std::size_t(best_index)] = 1;
      labels[d] = 1;
    }
  }
  return labels;
}

Curve evaluate(const std::vector<FrameTruth>& frames,
               const std::vector<std::vector<Detection>>& detections, const EvalSetting& setting,
               const EvalImage& image) {
  if (detections.size() != frames.size())
    throw InternalError("evaluate: one detection list per frame expected");
  struct Scored {
    double score;
    int label;
  };
  std::vector<Scored> pooled;
  Curve curve;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const bool day = frames[f].id.day();
    if ((setting.time == EvalSetting::Time::day && !day) ||
        (setting.time == EvalSetting::Time::night && day))
      continue;
    ++curve.images;
    const auto truth = evaluation_boxes(frames[f].objects, setting, image);
    for (const auto& box : truth) curve.regular_boxes += box.ignore ? 0 : 1;
    const auto labels = match_detections(truth, detections[f]);
    // Within an image in descending score order, as evalRes leaves them.
    std::vector<std::size_t> order(labels.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return detections[f][a].score > detections[f][b].score;
    });
    for (std::size_t d : order)
      if (labels[d] != -1) pooled.push_back({detections[f][d].score, labels[d]});
  }
  std::stable_sort(pooled.begin(), pooled.end(),
                   [](const Scored& a, const Scored& b) { return a.score > b.score; });
  double tp = 0, fp = 0;
  for (const auto& entry : pooled) {
    (entry.label == 1 ? tp : fp) += 1;
    curve.fppi.push_back(fp / double(std::max<std::size_t>(curve.images, 1)));
    curve.miss_rate.push_back(1 - tp / double(std::max<std::size_t>(curve.regular_boxes, 1)));
  }
  curve.final_recall = curve.regular_boxes ? tp / double(curve.regular_boxes) : 0;
  // compRoc: the last point with FPPI <= ref, recall 0 before the first point.
  double log_sum = 0;
  for (int k = 0; k < 9; ++k) {
    const double reference = std::pow(10.0, -2.0 + 0.25 * k);
    double miss = 1;
    for (std::size_t i = 0; i < curve.fppi.size() && curve.fppi[i] <= reference; ++i)
      miss = curve.miss_rate[i];
    curve.reference_miss_rates.push_back(miss);
    log_sum += std::log(std::max(1e-10, miss));
  }
  curve.lamr = std::exp(log_sum / 9);
  return curve;
}

namespace {

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> tokens;
  std::string token;
  std::istringstream in(line);
  if (separator == ' ') {
    while (in >> token) tokens.push_back(token);
  } else {
    while (std::getline(in, token, separator)) {
      token.erase(0, token.find_first_not_of(" \t\r"));
      token.erase(token.find_last_not_of(" \t\r") + 1);
      tokens.push_back(token);
    }
  }
  return tokens;
}

}  // namespace

std::vector<std::vector<Detection>> read_aggregated_detections(const std::string& path,
                                                               std::size_t frames) {
  std::ifstream in(path);
  if (!in) throw RuntimeError(fmt::format("{}: cannot read the detections", path));
  std::vector<std::vector<Detection>> detections(frames);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto tokens = split(line, ',');
    if (tokens.size() != 6)
      throw RuntimeError(fmt::format(
          "{}:{}: expected 6 comma-separated fields image_id,x,y,w,h,score, got {}: '{}'", path,
          number, tokens.size(), line));
    double values[6];
    for (int k = 0; k < 6; ++k)
      values[k] = parse_field_number(tokens[std::size_t(k)], path, number, k + 1);
    const long id = std::lround(values[0]);
    if (id < 1 || std::size_t(id) > frames || values[0] != double(id))
      throw RuntimeError(fmt::format("{}:{}: image_id {} is not in 1..{} (the frame list)", path,
                                     number, tokens[0], frames));
    if (values[3] < 0 || values[4] < 0)
      throw RuntimeError(fmt::format("{}:{}: negative box size", path, number));
    detections[std::size_t(id - 1)].push_back(
        {{values[1], values[2], values[3], values[4]}, values[5]});
  }
  return detections;
}

std::vector<std::vector<Detection>> read_per_image_detections(
    const std::string& directory, const std::vector<FrameTruth>& frames) {
  if (!fs::is_directory(directory))
    throw RuntimeError(fmt::format("{}: not a directory of per-image detection files", directory));
  std::vector<std::vector<Detection>> detections(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    fs::path path = fs::path(directory) / (frames[f].id.flat_key() + ".txt");
    if (!fs::exists(path)) path = fs::path(directory) / (frames[f].id.key() + ".txt");
    if (!fs::exists(path)) continue;
    std::ifstream in(path);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '%') continue;
      const auto tokens = split(line, ' ');
      if (tokens.size() != 6)
        throw RuntimeError(
            fmt::format("{}:{}: expected 'label x1 y1 x2 y2 score', got {} field(s): '{}'",
                        path.string(), number, tokens.size(), line));
      double values[5];
      for (int k = 0; k < 5; ++k)
        values[k] = parse_field_number(tokens[std::size_t(k) + 1], path.string(), number, k + 2);
      if (values[2] < values[0] || values[3] < values[1])
        throw RuntimeError(fmt::format("{}:{}: x2 < x1 or y2 < y1", path.string(), number));
      detections[f].push_back(
          {{values[0], values[1], values[2] - values[0], values[3] - values[1]}, values[4]});
    }
  }
  return detections;
}

std::vector<std::vector<Detection>> read_coco_detections(
    const std::string& path, const std::map<long, std::size_t>& image_ids, std::size_t frames) {
  std::ifstream in(path);
  if (!in) throw RuntimeError(fmt::format("{}: cannot read the detections", path));
  nlohmann::json results;
  try {
    results = nlohmann::json::parse(in);
  } catch (const std::exception& error) {
    throw RuntimeError(fmt::format("{}: not JSON: {}", path, error.what()));
  }
  if (!results.is_array())
    throw RuntimeError(fmt::format("{}: a COCO results array expected", path));
  std::vector<std::vector<Detection>> detections(frames);
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& entry = results[k];
    if (!entry.contains("image_id") || !entry.contains("bbox") || !entry.contains("score") ||
        entry["bbox"].size() != 4)
      throw RuntimeError(
          fmt::format("{}: entry {}: needs image_id, bbox [x, y, w, h] and score", path, k));
    const auto found = image_ids.find(entry["image_id"].get<long>());
    if (found == image_ids.end())
      throw RuntimeError(
          fmt::format("{}: entry {}: unknown image_id {}", path, k, entry["image_id"].dump()));
    const auto& b = entry["bbox"];
    detections[found->second].push_back(
        {{b[0].get<double>() + 1, b[1].get<double>() + 1, b[2].get<double>(), b[3].get<double>()},
         entry["score"].get<double>()});
  }
  return detections;
}

std::vector<FrameTruth> read_ground_truth(const std::string& annotation_dir,
                                          const std::vector<FrameId>& frames) {
  std::vector<FrameTruth> truth;
  for (const auto& id : frames) {
    fs::path path = fs::path(annotation_dir) / (id.flat_key() + ".txt");
    if (!fs::exists(path)) path = fs::path(annotation_dir) / (id.key() + ".txt");
    if (!fs::exists(path))
      throw RuntimeError(fmt::format("{}: no annotation for frame {} ({}.txt or {}.txt)",
                                     annotation_dir, id.key(), id.flat_key(), id.key()));
    truth.push_back({id, read_bbgt(path.string())});
  }
  return truth;
}

EvalGroundTruth read_coco_ground_truth(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RuntimeError(fmt::format("{}: cannot read the ground truth", path));
  const auto json = nlohmann::json::parse(in);
  EvalGroundTruth truth;
  truth.coco = true;
  const char* names[] = {"", "person", "occluded_person", "people", "person?", "cyclist"};
  for (const auto& image : json.at("images")) {
    FrameTruth frame;
    const auto id = parse_frame_key(image.value("frame", std::string()));
    if (id) frame.id = *id;  // set -> day/night
    truth.coco_ids[image.at("id").get<long>()] = truth.frames.size();
    truth.width = image.at("width").get<int>();
    truth.height = image.at("height").get<int>();
    truth.frames.push_back(frame);
  }
  for (const auto& annotation : json.at("annotations")) {
    const auto found = truth.coco_ids.find(annotation.at("image_id").get<long>());
    if (found == truth.coco_ids.end())
      throw RuntimeError(fmt::format("{}: annotation for unknown image {}", path,
                                     annotation.at("image_id").dump()));
    BbgtObject object;
    const int category = annotation.at("category_id").get<int>();
    object.label = category >= 1 && category <= 5 ? names[category] : "cyclist";
    const auto& b = annotation.at("bbox");
    object.box = {b[0].get<double>() + 1, b[1].get<double>() + 1, b[2].get<double>(),
                  b[3].get<double>()};
    object.occlusion = annotation.value("occlusion", 0);
    object.ignore = annotation.value("ignore", 0);
    truth.frames[found->second].objects.push_back(object);
  }
  return truth;
}

}  // namespace lwir::kaist
