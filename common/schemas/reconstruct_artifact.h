#pragma once
// reconstruct.h5 (docs/artifacts.md), the manifest of stage `reconstruct`, and the scene stacks
// it writes under reconstruct/ for a stack input; the one writer and reader, below the stages that
// read them (the report).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/io/artifact.h"
#include "common/recon/image_quality.h"
#include "common/recon/temperature_scores.h"

namespace lwir::schemas {

// reconstruct.h5 (docs/artifacts.md): the manifest of what a run reconstructed; the one writer
// and reader.
struct ReconstructArtifact {
  std::string method, input, input_kind;
  nlohmann::json input_sha256 = nlohmann::json::object();  // input file -> SHA-256
  nlohmann::json outputs = nlohmann::json::array();        // files under reconstruct/
  std::int64_t frames = 0, skipped = 0;
  double seconds_reconstructing = 0, frames_per_second = 0;
  std::optional<std::int64_t> nuc_bad_pixels;  // raw input only
  // Per frame, when the input stack holds the truth: PSNR and SSIM against each frame's own
  // range and with peak 1 (common/recon/image_quality.h).
  std::vector<recon::ImageScores> scores;
  // Per frame, when the stack also records its truth's temperature scale (sensor.h5's
  // `scene_kelvin`): each reconstruction as a temperature map, RMS error and PSNR in kelvin.
  std::vector<recon::TemperatureScore> temperature_scores;
};
void write_reconstruct_artifact(const std::string& path, const ReconstructArtifact& artifact,
                                const io::Provenance& provenance);
ReconstructArtifact read_reconstruct_artifact(const io::InputArtifact& input);

// The scenes of a stack input, reconstruct/<stem>.h5: /scene [frames][cells_y][cells_x] and
// /frame_index, each scene's index in the input stack.
struct SceneStack {
  int cells_x = 0, cells_y = 0;
  std::vector<float> scenes;
  std::vector<std::int64_t> frame_index;
};
void write_scene_stack(const std::string& path, const SceneStack& stack,
                       const io::Provenance& provenance);

}  // namespace lwir::schemas
