#include "common/schemas/reconstruct_artifact.h"

#include <fmt/format.h>

#include <array>

#include "common/core/errors.h"
#include "common/io/attribute_table.h"
#include "common/recon/image_scores_io.h"

namespace lwir::schemas {
namespace {

// reconstruct.h5's scalar root attributes: one table, written and read alike (the JSON
// `input_sha256` and `outputs`, and `nuc_bad_pixels` of a raw input, beside it).
using Row = io::AttributeRow<ReconstructArtifact>;
const std::array<Row, 7> kAttributes{{
    {"method", &ReconstructArtifact::method},
    {"input", &ReconstructArtifact::input},
    {"input_kind", &ReconstructArtifact::input_kind},
    {"frames", &ReconstructArtifact::frames},
    {"skipped", &ReconstructArtifact::skipped},
    {"seconds_reconstructing", &ReconstructArtifact::seconds_reconstructing},
    {"frames_per_second", &ReconstructArtifact::frames_per_second},
}};

}  // namespace

void write_reconstruct_artifact(const std::string& path, const ReconstructArtifact& artifact,
                                const io::Provenance& provenance) {
  if (!artifact.scores.empty() && artifact.scores.size() != std::size_t(artifact.frames))
    throw RuntimeError(fmt::format("{}: {} scored frames for {} frames", path,
                                   artifact.scores.size(), artifact.frames));
  io::ArtifactWriter writer(path, provenance);
  if (!artifact.scores.empty())
    recon::write_image_scores(writer, "/", artifact.scores, {artifact.scores.size()});
  if (!artifact.temperature_scores.empty()) {
    if (artifact.temperature_scores.size() != artifact.scores.size())
      throw RuntimeError(fmt::format("{}: {} frames scored in kelvin for {} scored frames", path,
                                     artifact.temperature_scores.size(), artifact.scores.size()));
    std::vector<double> rmse_k, range_k, psnr_db;
    for (const auto& score : artifact.temperature_scores) {
      rmse_k.push_back(score.rmse_k);
      range_k.push_back(score.range_k);
      psnr_db.push_back(score.psnr_range_db);
    }
    const io::Shape shape{artifact.temperature_scores.size()};
    writer.write("/rmse_k", rmse_k, shape);
    writer.write("/range_k", range_k, shape);
    writer.write("/psnr_kelvin_range_db", psnr_db, shape);
  }
  auto& file = writer.file();
  io::write_attributes(file, kAttributes, artifact);
  file.set_attribute("/", "input_sha256", artifact.input_sha256.dump());
  file.set_attribute("/", "outputs", artifact.outputs.dump());
  if (artifact.nuc_bad_pixels) file.set_attribute("/", "nuc_bad_pixels", *artifact.nuc_bad_pixels);
  writer.commit();
}

ReconstructArtifact read_reconstruct_artifact(const io::InputArtifact& input) {
  const auto& file = input.file();
  ReconstructArtifact artifact;
  io::read_attributes(file, kAttributes, artifact);
  const auto& path = input.record().path;
  artifact.input_sha256 = io::read_json_value(input, "input_sha256");
  artifact.outputs = io::read_json_value(input, "outputs");
  if (!artifact.input_sha256.is_object() || !artifact.outputs.is_array())
    throw RuntimeError(
        fmt::format("{}: 'input_sha256' must be a JSON object and 'outputs' a JSON list", path));
  if (artifact.frames <= 0)
    throw RuntimeError(fmt::format("{}: records {} frames", path, artifact.frames));
  if (file.has_attribute("/", "nuc_bad_pixels"))
    artifact.nuc_bad_pixels = file.int_attribute("/", "nuc_bad_pixels");
  if (file.exists("/psnr_range_db"))
    artifact.scores = recon::read_image_scores(input, "/", {std::uint64_t(artifact.frames)});
  if (file.exists("/rmse_k")) {
    const io::Shape shape{std::uint64_t(artifact.frames)};
    const auto rmse_k = input.read<double>("/rmse_k", shape).data;
    const auto range_k = input.read<double>("/range_k", shape).data;
    const auto psnr_db = input.read<double>("/psnr_kelvin_range_db", shape).data;
    for (std::size_t k = 0; k < rmse_k.size(); ++k)
      artifact.temperature_scores.push_back({rmse_k[k], range_k[k], psnr_db[k]});
  }
  return artifact;
}

void write_scene_stack(const std::string& path, const SceneStack& stack,
                       const io::Provenance& provenance) {
  const std::uint64_t count = stack.frame_index.size();
  const std::uint64_t h = std::uint64_t(stack.cells_y), w = std::uint64_t(stack.cells_x);
  if (stack.scenes.size() != count * h * w)
    throw RuntimeError(fmt::format("{}: {} scene values for {} frames of {}x{} cells", path,
                                   stack.scenes.size(), count, stack.cells_x, stack.cells_y));
  io::ArtifactWriter writer(path, provenance);
  writer.write("/scene", stack.scenes, {count, h, w});
  writer.write("/frame_index", stack.frame_index, {count});
  writer.commit();
}

}  // namespace lwir::schemas
