#include "common/stages/kaist_eval.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/core/code_version.h"
#include "common/core/errors.h"
#include "common/io/atomic_file.h"
#include "common/io/curve_plot.h"
#include "common/io/hdf5_file.h"
#include "common/io/input_files.h"
#include "common/kaist/evaluation.h"
#include "common/kaist/evaluation_config.h"
#include "common/kaist/kaist_layout.h"
#include "common/logging/log.h"

namespace lwir::stages {
namespace {

namespace fs = std::filesystem;

std::vector<std::vector<kaist::Detection>> read_detections(const std::string& path,
                                                           const kaist::EvalGroundTruth& truth) {
  if (fs::is_directory(path)) return kaist::read_per_image_detections(path, truth.frames);
  if (fs::path(path).extension() == ".json") {
    std::map<long, std::size_t> ids = truth.coco_ids;
    if (ids.empty())  // bbGt ground truth: COCO image ids are 1-based frame-list positions
      for (std::size_t f = 0; f < truth.frames.size(); ++f) ids[long(f + 1)] = f;
    return kaist::read_coco_detections(path, ids, truth.frames.size());
  }
  return kaist::read_aggregated_detections(path, truth.frames.size());
}

// --detections A,B,...: the detection files (their names then their stems).
void take_detections_option(cli::StageContext& context, kaist::EvalConfig& config) {
  if (context.option("detections").empty()) return;
  config.detections.clear();
  std::string list = context.option("detections");
  for (std::size_t start = 0; start <= list.size();) {
    const auto comma = list.find(',', start);
    config.detections.push_back(list.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  config.names.clear();
}

// Up to date when the artifact was made from this slice and code with these detections and its
// input files (docs/pipeline.md) have not changed since: nothing is recomputed.
bool up_to_date(cli::StageContext& context, const std::string& detections_key) {
  const auto artifact_path = context.output_path(context.stage().artifact);
  if (!fs::exists(artifact_path)) return false;
  try {
    const auto previous = io::Hdf5File::open_read_only(artifact_path.string());
    if (previous.string_attribute("/", "config_sha256") == context.provenance().config_sha256 &&
        previous.string_attribute("/", "code_version") == code_version() &&
        previous.has_attribute("/", "detections") &&
        previous.string_attribute("/", "detections") == detections_key &&
        io::artifact_input_changes(artifact_path).empty() && previous.exists("/input_files")) {
      logging::log_info("{}: up to date (same config, code, detections and input files)",
                        artifact_path.string());
      return true;
    }
  } catch (const std::exception&) {
    // unreadable: computed again
  }
  return false;
}

// The ground truth: COCO JSON, or a bbGt directory with its frame list.
kaist::EvalGroundTruth read_truth(cli::StageContext& context, const kaist::EvalConfig& config) {
  kaist::EvalGroundTruth truth;
  if (fs::path(config.ground_truth).extension() == ".json")
    return kaist::read_coco_ground_truth(config.ground_truth);
  if (config.frame_list.empty())
    throw ConfigError(
        fmt::format("{}: kaist_eval.frame_list: a bbGt ground-truth directory needs the frame list",
                    context.config().file_path()));
  truth.frames =
      kaist::read_ground_truth(config.ground_truth, kaist::read_frame_list(config.frame_list));
  return truth;
}

// Every detector under every standard setting: the LAMR table, the CSV and the curves by setting.
struct EvalResults {
  nlohmann::json table = nlohmann::json::object();
  std::string csv = "detector,setting,lamr_percent,final_recall,images,regular_boxes\n";
  std::map<std::string, std::vector<io::Curve>> plots;
};

EvalResults evaluate_detectors(const kaist::EvalConfig& config,
                               const kaist::EvalGroundTruth& truth) {
  kaist::EvalImage image;
  image.width = config.image_width > 0 ? config.image_width : truth.width;
  image.height = config.image_height > 0 ? config.image_height : truth.height;
  const double scale = config.height_scale > 0 ? config.height_scale
                       : truth.coco            ? image.height / 256.0
                                               : 1.0;
  image.margin = config.border_margin >= 0 ? config.border_margin : 5 * scale;
  const auto settings = kaist::standard_settings(scale);
  logging::log_info("{} frames, {}x{} images, height scale {:.3f}, border margin {:.2f}",
                    truth.frames.size(), image.width, image.height, scale, image.margin);
  EvalResults results;
  for (std::size_t d = 0; d < config.detections.size(); ++d) {
    const std::string& path = config.detections[d];
    const std::string name =
        config.names.empty() ? fs::path(path).stem().string() : config.names[d];
    const auto detections = read_detections(path, truth);
    std::string line = name + ":";
    for (const auto& setting : settings) {
      const auto curve = kaist::evaluate(truth.frames, detections, setting, image);
      results.table[name][setting.name] = {{"lamr_percent", 100 * curve.lamr},
                                           {"final_recall", curve.final_recall},
                                           {"reference_miss_rates", curve.reference_miss_rates},
                                           {"images", curve.images},
                                           {"regular_boxes", curve.regular_boxes}};
      results.csv +=
          fmt::format("{},{},{:.4f},{:.6f},{},{}\n", name, setting.name, 100 * curve.lamr,
                      curve.final_recall, curve.images, curve.regular_boxes);
      results.plots[setting.name].push_back(
          {fmt::format("{:.2f}% {}", 100 * curve.lamr, name), curve.fppi, curve.miss_rate, false});
      line += fmt::format(" {} {:.2f}", setting.name, 100 * curve.lamr);
    }
    logging::log_info("{}", line);
  }
  return results;
}

void write_results(cli::StageContext& context, const kaist::EvalConfig& config,
                   EvalResults& results, const std::string& detections_key) {
  io::write_text_atomically(context.side_output("kaist_eval.json"), results.table.dump(1));
  io::write_text_atomically(context.side_output("kaist_eval.csv"), results.csv);
  for (auto& [setting, curves] : results.plots) {
    std::sort(curves.begin(), curves.end(),
              [](const auto& a, const auto& b) { return std::stod(a.label) < std::stod(b.label); });
    io::CurvePlot plot;
    plot.title = setting;
    plot.x_label = "false positives per image";
    plot.y_label = "miss rate";
    plot.x_min = 1e-2;
    plot.x_max = 1;
    plot.y_min = 1e-2;
    plot.y_max = 1;
    plot.log_x = plot.log_y = true;
    plot.curves = curves;
    io::write_curve_plots(context.side_output("kaist_eval_" + setting + ".png").string(), {plot});
  }
  io::ArtifactWriter writer(context.output_path(context.stage().artifact).string(),
                            context.provenance());
  io::write_json_attribute(writer, "results", results.table);  // also a dataset: in the data hash
  writer.file().set_attribute("/", "ground_truth", config.ground_truth);
  writer.file().set_attribute("/", "detections", detections_key);
  writer.commit();
}

}  // namespace

void run_kaist_eval(cli::StageContext& context) {
  auto config = context.parse("kaist_eval", kaist::parse_eval_config);
  take_detections_option(context, config);
  const std::string detections_key = fmt::format("{}", fmt::join(config.detections, ","));
  if (up_to_date(context, detections_key)) return;
  // Every file read is an input by content (common/io/input_files.h).
  // (A missing one is reported by its reader below, with what it should have held.)
  for (const auto& path : {config.ground_truth, config.frame_list})
    if (!path.empty() && fs::exists(path)) io::note_input_path(path);
  for (const auto& path : config.detections)
    if (fs::exists(path)) io::note_input_path(path);
  const auto truth = read_truth(context, config);
  auto results = evaluate_detectors(config, truth);
  write_results(context, config, results, detections_key);
}

}  // namespace lwir::stages
