#include "common/recon/ustar_artifact.h"

#include <fmt/format.h>

#include <array>

#include "common/core/errors.h"
#include "common/io/attribute_table.h"
#include "common/recon/image_scores_io.h"

namespace lwir::recon {
namespace {

using Row = io::AttributeRow<UstarSummary>;
const std::array<Row, 15> kAttributes{{
    {"cells_x", &UstarSummary::cells_x},
    {"cells_y", &UstarSummary::cells_y},
    {"terms", &UstarSummary::terms},
    {"decoder_fitted", &UstarSummary::decoder_fitted},
    {"iterations", &UstarSummary::iterations},
    {"evaluations", &UstarSummary::evaluations},
    {"seconds", &UstarSummary::seconds},
    {"initial_objective", &UstarSummary::initial_objective},
    {"objective", &UstarSummary::objective},
    {"relative_error", &UstarSummary::relative_error},
    {"flat_field_error", &UstarSummary::flat_field_error},
    {"flat_field_weight", &UstarSummary::flat_field_weight},
    {"fit_objective", &UstarSummary::fit_objective},
    {"decoder_flat_gain", &UstarSummary::decoder_flat_gain},
    {"stop_reason", &UstarSummary::stop_reason},
}};

}  // namespace

std::string ustar_objective_description(const UstarConfig& config) {
  if (config.objective == UstarObjective::frobenius)
    return "Frobenius distance to F* + flat-field term";
  return fmt::format("mean |U* y - {}|^2 over {} training scenes",
                     config.scene_target == SceneTarget::fstar ? "F* y" : "x",
                     config.training_scenes);
}

void write_ustar_artifact(const std::string& path, const UstarModel& model,
                          const UstarFitReport& report, const QualityReport& quality,
                          const UstarConfig& config, const std::vector<float>& flat_response,
                          const nlohmann::json& noise_figures, const io::Provenance& provenance) {
  io::ArtifactWriter writer(path, provenance);
  io::write_json_attribute(writer, "noise_figures", noise_figures);
  {
    const std::uint64_t scenes = quality.scenes.size();
    std::vector<ImageScores> scores;
    std::vector<double> seconds;
    for (const auto* method : {&quality.decoder, &quality.ustar, &quality.fstar}) {
      scores.insert(scores.end(), method->scores.begin(), method->scores.end());
      seconds.push_back(method->seconds_per_frame);
    }
    write_image_scores(writer, "/quality/", scores, {3, scenes});
    writer.write("/quality/seconds_per_frame", seconds, {3});
    nlohmann::json names = nlohmann::json::array();
    for (const auto& scene : quality.scenes) names.push_back(scene.name);
    writer.file().create_group("/quality/meta");
    writer.file().set_attribute("/quality/meta", "scenes", names.dump());
    writer.file().set_attribute("/quality/meta", "methods", std::string(R"(["U^-1","U*","F*"])"));
  }
  const std::uint64_t n = model.size(), terms = std::uint64_t(model.terms);
  writer.write("/alpha", model.alpha, {terms, n});
  writer.write("/beta", model.beta, {terms, n});
  writer.write("/u", model.u, {n});
  writer.write("/v", model.v, {n});
  writer.write("/decoder", model.decoder,
               {terms, std::uint64_t(model.height), std::uint64_t(model.width)});
  writer.write("/flat_response", flat_response,
               {std::uint64_t(model.height), std::uint64_t(model.width)});
  writer.write("/fit/objective_history", report.objective_history,
               {report.objective_history.size()});
  UstarSummary summary;
  summary.cells_x = model.width;
  summary.cells_y = model.height;
  summary.terms = model.terms;
  summary.decoder_fitted = config.fit_decoder ? 1 : 0;
  summary.iterations = report.iterations;
  summary.evaluations = report.evaluations;
  summary.seconds = report.seconds;
  summary.initial_objective = report.initial_objective;
  summary.objective = report.objective;
  summary.relative_error = report.relative_error;
  summary.flat_field_error = report.flat_field_error;
  summary.flat_field_weight = config.flat_field_weight;
  summary.fit_objective = ustar_objective_description(config);
  summary.decoder_flat_gain = quality.decoder_gain;
  summary.stop_reason =
      report.stop_reason.empty() ? "converged or iteration cap" : report.stop_reason;
  io::write_attributes(writer.file(), kAttributes, summary);
  writer.commit();
}

UstarModel read_ustar_model(const io::InputArtifact& artifact) {
  const auto& file = artifact.file();
  UstarModel model;
  model.width = int(file.int_attribute("/", "cells_x"));
  model.height = int(file.int_attribute("/", "cells_y"));
  model.terms = int(file.int_attribute("/", "terms"));
  const std::uint64_t n = model.size(), terms = std::uint64_t(model.terms);
  model.alpha = artifact.read<double>("/alpha", {terms, n}).data;
  model.beta = artifact.read<double>("/beta", {terms, n}).data;
  model.u = artifact.read<double>("/u", {n}).data;
  model.v = artifact.read<double>("/v", {n}).data;
  model.decoder = artifact
                      .read<double>("/decoder", {terms, std::uint64_t(model.height),
                                                 std::uint64_t(model.width)})
                      .data;
  return model;
}

std::vector<float> read_flat_response(const io::InputArtifact& input) {
  if (!input.file().exists("/flat_response"))
    throw RuntimeError(
        input.record().path +
        ": no /flat_response (written by bfgs-fit since session 11); rerun bfgs-fit");
  const auto& file = input.file();
  return input
      .read<float>("/flat_response", {std::uint64_t(file.int_attribute("/", "cells_y")),
                                      std::uint64_t(file.int_attribute("/", "cells_x"))})
      .data;
}

UstarSummary read_ustar_summary(const io::InputArtifact& input) {
  const auto& file = input.file();
  UstarSummary summary;
  io::read_attributes(file, kAttributes, summary);
  summary.methods = nlohmann::json::parse(file.string_attribute("/quality/meta", "methods"))
                        .get<std::vector<std::string>>();
  summary.scenes = nlohmann::json::parse(file.string_attribute("/quality/meta", "scenes"))
                       .get<std::vector<std::string>>();
  const std::uint64_t methods = summary.methods.size(), scenes = summary.scenes.size();
  summary.scores = read_image_scores(input, "/quality/", {methods, scenes});
  if (file.has_attribute("/", "noise_figures"))
    summary.noise_figures = io::read_json_value(input, "noise_figures");
  return summary;
}

}  // namespace lwir::recon
