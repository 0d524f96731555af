#pragma once
// mtf.h5 and lens_mtf.h5 (docs/artifacts.md), the artifacts of stages `mtf` and `lens-mtf`: the
// MTF table and the first noise draw's reconstruction of each point; the one writer and reader,
// below the stages that read them (mtf-compare, the report).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/io/artifact.h"

namespace lwir::schemas {

// The JSON attribute `table` (design, decoders, cells, noise_sigma, points: direction, angle_deg,
// status, MTF50) and /reconstructions [points][cells_y][cells_x], the first noise draw's
// reconstruction of each point (zeros outside the field).
struct MtfArtifact {
  nlohmann::json table;
  std::vector<float> reconstructions;
  std::uint64_t points = 0, cells_x = 0, cells_y = 0;
};
void write_mtf_artifact(const std::string& path, const MtfArtifact& artifact,
                        const io::Provenance& provenance);
nlohmann::json read_mtf_table(const io::InputArtifact& input);

}  // namespace lwir::schemas
